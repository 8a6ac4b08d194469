# The paths of paths_kinematic.yaml on the Bullet robot with the real firmware, the controller
# fed its odometry: STSMC against SMC on 12 paths it was never tuned on.
name: claims_paths_bullet
base: ../path_family.yaml
seed: 106
controllers: [stsmc, smc]
sweeps:
  - key: reference.path_family.family
    values: [turns, lane_change, figure_eight]
  - key: reference.path_family.path_seed
    values: [1, 2, 3, 4]
overrides: ["reference.path_family.legs=6", "robot.backend=bullet"]
