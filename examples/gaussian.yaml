# Gaussian sets with scikit-fuzzy's Mamdani centroid: constants are computed numerically
# (exact: false); the bounds are certified on a certified lower envelope of F
# (docs/eventual.rst, Lemmas M and E). The sets are chosen so that
# symmetric pairs fire equally at u = 0 (NS/PS at e^-2, NB/PB at e^-8), hence F(0) = 0.
description: Gaussian sets, centroid defuzzification, d = 10
distance: 10
defuzzify: centroid
input:
  universe: [-10, 50]
  points: 601
  terms:
    NB: [gaussmf, -10, 2.5]
    NS: [gaussmf, -4, 2]
    ZE: [gaussmf, 0, 3]
    PS: [gaussmf, 12, 6]
    PB: [gaussmf, 50, 12.5]
output:
  universe: [-1, 1]
  points: 201
  terms:
    NB: [gaussmf, -1, 0.25]
    NS: [gaussmf, -0.4, 0.15]
    ZE: [gaussmf, 0, 0.1]
    PS: [gaussmf, 0.4, 0.15]
    PB: [gaussmf, 1, 0.25]
rules:
  - [NB, NB]
  - [NS, NS]
  - [ZE, ZE]
  - [PS, PS]
  - [PB, PB]
