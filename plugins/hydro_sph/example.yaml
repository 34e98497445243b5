# The `sph` hydro module with every parameter at its default (the paper's choices).
hydro:
  plugin: sph
  smoothing: global     # global (the paper) | adaptive (per-particle h, grad-h terms)
  neighbours: 50        # target neighbour count within 2h (median in global mode)
  alpha: 1.0            # eq. 2.4
  beta: 2.0             # eq. 2.4
  eta2: 0.01            # eq. 2.5: eta^2 = 0.01 h^2
  conduction: 0.25      # eq. 2.10: g (0 = off; 0.5 above Mach 10)
  courant: 0.3          # Monaghan (1989) Courant coefficient
  force_factor: 0.25    # (h/|a|)^(1/2) coefficient
  dimensions: 3
