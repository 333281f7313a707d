# The obstacle field of examples/obstacles.yaml with every NSB option of docs/nsb.rst on:
# a robot-robot safe distance, the swarm's centroid (not each robot) sent to the goal,
# hysteresis on the task activation, a tangential escape round obstacles and adaptive
# sub-steps. The paper's composition is examples/obstacles.yaml.
# Run:  fuzzynsb simulate examples/nsb_options.yaml --out runs/opt --animate runs/opt/swarm.gif
rules: paper.yaml
robots:
  count: 20
  dim: 2
  init: {box: [[0, 0], [100, 100]]}
  seed: 1
  safe_distance: 2
obstacles:
  - {at: [160, 190], safe_distance: 25}
  - {at: [230, 140], safe_distance: 20}
  - {at: [250, 260], safe_distance: 30}
  - {at: [330, 310], safe_distance: 20}
  - {at: [380, 420], safe_distance: 15}
  - {at: [120, 320], safe_distance: 25}
goal: {at: [450, 450], tolerance: 5, task: centroid}
nsb: {hysteresis: 0.2, escape: true}
gains: {k_vo: -1.0, k_vg: 0.02}
time: {dt: 0.05, steps: 6000, adaptive: true}
