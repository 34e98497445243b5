# The barotropic gas of star-formation runs: isothermal at 10 K below 1e-13 g/cm^3, adiabatic
# (gamma 7/5) above, as the collapse of a core turns opaque.
eos:
  plugin: barotropic
  temperature: 10 K
  mu: 2.33
  rho_crit: 1.0e-13 g/cm^3
  gamma: 1.4
