# The draws the CI suite's distribution checks are judged over (suite.yaml): STSMC and SMC on
# 12 paths drawn from three families with sharp turns, on the unicycle behind the real firmware
# (scenarios/path_family.yaml). 24 runs of a fraction of a second each.
name: ci_draws
base: ../path_family.yaml
seed: 107
controllers: [stsmc, smc]
sweeps:
  - key: reference.path_family.family
    values: [turns, lane_change, figure_eight]
  - key: reference.path_family.path_seed
    values: [11, 12, 13, 14]
