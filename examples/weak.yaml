# Weak attraction (Nf = 2, d = 10): F climbs only to 0.08 at u = 80, so distant robots pull
# little while the repulsion is as strong as in paper.yaml.
description: Weak attraction, d = 10, Nf = 2
distance: 10
partition:
  u: [-10, -5, 0, 10, 80]
  a: [-1, -0.4, 0, 0.02, 0.08]
