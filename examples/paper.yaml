# The reference design (Table 1 of the paper: d = 10, Nf = 3, G_amin = 0.02).
# Triangular input sets forming a partition of unity with peaks
# u = (-10, -6, -3, 0, 10, 25, 50); output centres a = (-1, -0.6, -0.3, 0, 0.2, 0.5, 1).
description: Paper design (Table 1), d = 10, Nf = 3
distance: 10.0
defuzzify: center-average
input:
  universe: [-10, 50]
  terms:
    NB: [trimf, -10, -10, -6]
    NM: [trimf, -10, -6, -3]
    NS: [trimf, -6, -3, 0]
    ZE: [trimf, -3, 0, 10]
    PS: [trimf, 0, 10, 25]
    PM: [trimf, 10, 25, 50]
    PB: [trimf, 25, 50, 50]
output:
  universe: [-1, 1]
  terms:
    NB: [trimf, -1.4, -1, -0.6]
    NM: [trimf, -1, -0.6, -0.3]
    NS: [trimf, -0.6, -0.3, 0]
    ZE: [trimf, -0.3, 0, 0.2]
    PS: [trimf, 0, 0.2, 0.5]
    PM: [trimf, 0.2, 0.5, 1]
    PB: [trimf, 0.5, 1, 1.5]
rules:
  - [NB, NB]
  - [NM, NM]
  - [NS, NS]
  - [ZE, ZE]
  - [PS, PS]
  - [PM, PM]
  - [PB, PB]
