# Sink particles for a collapsing 1 Msun core: gas denser than 1e-12 g/cm^3 that passes the
# creation checks becomes a sink of accretion radius 5e14 cm (33 au); bound gas falling inside is
# accreted. Run with an EOS that stiffens first (barotropic) and tree or direct gravity.
sinks:
  plugin: bbp95
  density_threshold: 1.0e-12 g/cm^3
  accretion_radius: 5.0e14 cm
