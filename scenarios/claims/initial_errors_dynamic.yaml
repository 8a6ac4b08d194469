# The claims on the velocity response identified on real Pioneer 3-DX robots (robot.backend:
# dynamic, the published set; docs/identify.md): the paper's path from the 12 initial errors of
# initial_errors_ideal.yaml. tools/paper_claims.py, section 9.
name: claims_initial_errors_dynamic
base: ../paper_path.yaml
seed: 101
controllers: [stsmc, smc, smc_bl, fl]
overrides: ["robot.backend=dynamic"]
monte_carlo:
  samples: 12
  parameters:
    - {key: robot.initial_pose.x_m, distribution: uniform, min: -1.3, max: -0.3}
    - {key: robot.initial_pose.y_m, distribution: uniform, min: -1.0, max: 0.0}
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: -40, max: 60}
