# The goal straight behind an obstacle: the swarm starts around (50, 50), the goal is at
# (450, 450) and one large obstacle sits on the diagonal between them (docs/nsb.rst, options).
# Run:  fuzzynsb simulate examples/behind.yaml --set nsb.escape=true
rules: paper.yaml
robots:
  count: 20
  dim: 2
  init: {box: [[0, 0], [100, 100]]}
  seed: 1
obstacles:
  - {at: [250, 250], safe_distance: 50}
goal: {at: [450, 450], tolerance: 25}
gains: {k_vo: -1.0, k_vg: 0.02}
time: {dt: 0.05, steps: 6000}
