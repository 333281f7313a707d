# NSB multitasking in three dimensions: a swarm crosses a cube past two spherical obstacles.
# Run:  fuzzynsb simulate examples/3d.yaml --out runs/3d
rules: paper.yaml
robots:
  count: 30
  dim: 3
  init: {box: [[0, 0, 0], [60, 60, 60]]}
  seed: 3
obstacles:
  - {at: [120, 110, 130], safe_distance: 30}
  - {at: [190, 200, 180], safe_distance: 25}
goal: {at: [260, 260, 260], tolerance: 25}
gains: {k_vo: -1.0, k_vg: 0.02}
time: {dt: 0.05, steps: 6000}
