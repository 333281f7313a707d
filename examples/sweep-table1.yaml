# A Table-1-like study: the paper's design scaled to sigma_s* = 10 and 30, for N = 5, 10, 20
# robots in the plane and in space. Each point runs what `fuzzynsb verify` decides (the
# certified R*, the eventual radius, the widest equilibrium found, the paper's sigma and its
# verdict under each reading) on a count budget, so the results are the same on any machine.
# Run:  fuzzynsb sweep examples/sweep-table1.yaml --out runs/table1-sweep
description: paper design, N x sigma_s* x dimension
task: verify
rules: paper.yaml
counts: {evaluations: 200, runs: 4, steps: 5000, continued: 2}
grid:
  robots: [5, 10, 20]
  distance: [10, 30]
  dim: [2, 3]
