# Twice the attraction of paper.yaml (same repulsion), written in the shorthand.
description: Strong attraction, d = 10, Nf = 3
distance: 10
partition:
  u: [-10, -6, -3, 0, 10, 25, 50]
  a: [-1, -0.6, -0.3, 0, 0.4, 1, 2]
