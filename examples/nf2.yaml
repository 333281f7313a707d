# Nf = 2: five triangular sets (partition shorthand), d = 5.
description: Nf = 2 partition design, d = 5
distance: 5
partition:
  u: [-5, -2.5, 0, 5, 20]
  a: [-1, -0.4, 0, 0.3, 1]
