# A non-monotone attraction (Nf = 3, d = 10): F rises to 0.3 at u = 5, dips to 0.05 at u = 15,
# then rises again to 1 at u = 50; still F > 0 for u > 0 and F < 0 on (-d, 0).
description: Non-monotone attraction (rise, dip, rise), d = 10, Nf = 3
distance: 10
partition:
  u: [-10, -6, -3, 0, 5, 15, 50]
  a: [-1, -0.6, -0.3, 0, 0.3, 0.05, 1]
