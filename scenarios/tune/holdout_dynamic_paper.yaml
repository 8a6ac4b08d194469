# The paper's gains of STSMC and SMC on the draws of holdout_dynamic_{stsmc,smc}.yaml (the same
# seed and parameters): the velocity response identified on real Pioneers, the paper's path and
# the step into a turn. tools/identification.py pairs them with the tuned gains.
name: holdout_dynamic_paper
bases: [../paper_path.yaml, ../step_turn.yaml]
seed: 9002
controllers: [stsmc, smc]
overrides: ["robot.backend=dynamic"]
monte_carlo:
  samples: 8
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: "robot.dynamic.theta[0]", distribution: uniform, min: 0.2669, max: 0.8007}
    - {key: "robot.dynamic.theta[1]", distribution: uniform, min: 0.1084, max: 0.3252}
