# Trapezoidal sets that overlap but are NOT a partition of unity: F is piecewise
# linear-fractional, still computed in exact rational arithmetic (centre-average).
# The centre of a trapezoidal output set is the middle of its plateau.
description: Trapezoidal sets (Nf = 2), d = 10
distance: 10
defuzzify: center-average
input:
  universe: [-10, 40]
  terms:
    NB: [trapmf, -10, -10, -8, -4]
    NS: [trapmf, -8, -5, -3, 0]
    ZE: [trapmf, -3, 0, 0, 5]
    PS: [trapmf, 0, 5, 15, 25]
    PB: [trapmf, 15, 30, 40, 40]
output:
  universe: [-1, 1]
  terms:
    NB: [trapmf, -1, -1, -0.9, -0.6]
    NS: [trapmf, -0.8, -0.6, -0.4, -0.2]
    ZE: [trapmf, -0.2, -0.05, 0.05, 0.2]
    PS: [trapmf, 0.1, 0.3, 0.5, 0.7]
    PB: [trapmf, 0.6, 0.9, 1, 1]
rules:
  - [NB, NB]
  - [NS, NS]
  - [ZE, ZE]
  - [PS, PS]
  - [PB, PB]
