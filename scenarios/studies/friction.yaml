# STSMC against SMC and boundary-layer SMC on floors from ice to rubber grip: the friction
# coefficient of the whole floor, with three Monte-Carlo starting poses each.
name: friction
base: bases/friction.yaml
seed: 31
controllers: [stsmc, smc, smc_bl]
sweeps:
  - {key: "disturbances[0].friction", values: [0.1, 0.2, 0.4, 0.9]}
monte_carlo:
  samples: 3
  parameters:
    - {key: robot.initial_pose.x_m, distribution: uniform, min: -1.0, max: -0.4}
    - {key: robot.initial_pose.theta_deg, distribution: normal, mean: 10, std: 10}
