# The paper's experiment (the Bullet robot with the real firmware, scenarios/paper_path_bullet.yaml)
# from 8 initial errors drawn as initial_errors_ideal.yaml draws them.
name: claims_initial_errors_bullet
base: ../paper_path_bullet.yaml
seed: 102
controllers: [stsmc, smc, smc_bl, fl]
monte_carlo:
  samples: 8
  parameters:
    - {key: robot.initial_pose.x_m, distribution: uniform, min: -1.3, max: -0.3}
    - {key: robot.initial_pose.y_m, distribution: uniform, min: -1.0, max: 0.0}
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: -40, max: 60}
