# Isothermal gas at 70 K, mu = 2.33 (the paper's isothermal runs).
eos:
  plugin: isothermal
  temperature: 70 K     # omit to keep each particle's initial temperature
  mu: 2.33
