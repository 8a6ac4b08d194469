# Actuator lag against chattering: the paper's path on the dynamic backend (the velocity model
# identified on real Pioneers, docs/identify.md) with its time constants scaled. th2 sets
# tau_w = th2 / th6 (0.02 .. 0.41 s; the published 0.20 s at th2 = 0.2168), th1 sets tau_v =
# th1 / th4 (0.14 s and the published 0.56 s); 6 initial errors each, the same for STSMC and
# SMC. tools/identification.py compares them paired per lag (docs/identify.md).
name: lag_chattering
base: ../paper_path.yaml
seed: 109
controllers: [stsmc, smc]
overrides: ["robot.backend=dynamic"]
sweeps:
  - key: robot.dynamic.theta[0]
    values: [0.1335, 0.5338]
  - key: robot.dynamic.theta[1]
    values: [0.02168, 0.0542, 0.1084, 0.2168, 0.4336]
monte_carlo:
  samples: 6
  parameters:
    - {key: robot.initial_pose.x_m, distribution: uniform, min: -1.3, max: -0.3}
    - {key: robot.initial_pose.y_m, distribution: uniform, min: -1.0, max: 0.0}
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: -40, max: 60}
