# A denser obstacle field: twelve obstacles in a staggered grid across the diagonal from the
# start box to the goal (docs/nsb.rst, options).
# Run:  fuzzynsb simulate examples/forest.yaml
rules: paper.yaml
robots:
  count: 20
  dim: 2
  init: {box: [[0, 0], [100, 100]]}
  seed: 1
obstacles:
  - {at: [150, 150], safe_distance: 18}
  - {at: [210, 130], safe_distance: 18}
  - {at: [130, 210], safe_distance: 18}
  - {at: [220, 220], safe_distance: 20}
  - {at: [280, 200], safe_distance: 18}
  - {at: [200, 280], safe_distance: 18}
  - {at: [290, 290], safe_distance: 20}
  - {at: [350, 270], safe_distance: 18}
  - {at: [270, 350], safe_distance: 18}
  - {at: [360, 360], safe_distance: 20}
  - {at: [410, 340], safe_distance: 15}
  - {at: [340, 410], safe_distance: 15}
goal: {at: [450, 450], tolerance: 25}
gains: {k_vo: -1.0, k_vg: 0.02}
time: {dt: 0.05, steps: 6000}
