# NSB multitasking (the paper's Fig. 6): obstacle avoidance > goal > swarm keeping.
# Twenty robots start in the lower-left corner of the paper's [0, 500]^2 field, reach the goal
# in the upper-right corner and pass a field of point obstacles on the way.
# The goal tolerance is larger than the swarm's natural radius (about d = 10 for 20 robots):
# robots repel each other inside d, so they cannot all fit in a smaller circle (docs/nsb.rst).
# This is the paper's composition as printed, and it does NOT meet its own safety numbers: a
# robot ends 0.34 inside a safe circle, the goal task chatters (about 3,900 switches) and the
# run stops at time.steps without settling; `simulate` flags all three. The NSB options of
# docs/nsb.rst (examples/nsb_options.yaml: hysteresis, escape, the robot-robot safety task)
# are the fix.
# Run:  fuzzynsb simulate examples/obstacles.yaml --out runs/obs --animate runs/obs/swarm.gif
rules: paper.yaml
robots:
  count: 20
  dim: 2
  init: {box: [[0, 0], [100, 100]]}
  seed: 1
obstacles:
  - {at: [160, 190], safe_distance: 25}
  - {at: [230, 140], safe_distance: 20}
  - {at: [250, 260], safe_distance: 30}
  - {at: [330, 310], safe_distance: 20}
  - {at: [380, 420], safe_distance: 15}
  - {at: [120, 320], safe_distance: 25}
goal: {at: [450, 450], tolerance: 25}
gains: {k_vo: -1.0, k_vg: 0.02}
time: {dt: 0.05, steps: 6000}
