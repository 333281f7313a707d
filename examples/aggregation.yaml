# Pure aggregation, eq. (8) (the paper's Fig. 5): no obstacles, no goal.
# Twenty robots start uniformly in the paper's [0, 500]^2 field and gather around their
# centroid, which stays fixed. Run:  fuzzynsb simulate examples/aggregation.yaml --out runs/agg
rules: paper.yaml
robots:
  count: 20
  dim: 2
  init: {box: [[0, 0], [500, 500]]}
  seed: 1
time: {dt: 0.05, steps: 20000, tol: 1.0e-4}
