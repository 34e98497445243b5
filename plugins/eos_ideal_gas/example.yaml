# Ideal gas, gamma = 5/3 (a Sod tube in code units would use gamma: 1.4).
eos:
  plugin: ideal_gas
  gamma: 1.6666666666666667
  mu: 2.33
