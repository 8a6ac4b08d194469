# The paper's simulation (the ideal unicycle, scenarios/paper_path_ideal.yaml) from 12 initial
# errors, drawn: the robot's start anywhere in a 1 m x 1 m square around the bundled start,
# heading -40 .. 60 deg. tools/paper_claims.py reads it for the reaching, settling and
# convergence claims (docs/paper_claims.md).
name: claims_initial_errors_ideal
base: ../paper_path_ideal.yaml
seed: 101
controllers: [stsmc, smc, smc_bl, fl]
monte_carlo:
  samples: 12
  parameters:
    - {key: robot.initial_pose.x_m, distribution: uniform, min: -1.3, max: -0.3}
    - {key: robot.initial_pose.y_m, distribution: uniform, min: -1.0, max: 0.0}
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: -40, max: 60}
