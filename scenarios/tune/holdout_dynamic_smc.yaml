# The tuned smc gains (the README's table, as rounded there) on the velocity response identified
# on real Pioneers (robot.backend: dynamic): the paper's path and the step into a turn, 8 draws
# of the wheel radius (+-2 %) and of th1, th2 (0.5 .. 1.5 times the published), the same draws
# as holdout_dynamic_stsmc.yaml and holdout_dynamic_paper.yaml (the same seed and
# parameters). No push: the model has no body to push. tools/identification.py pairs them.
name: holdout_dynamic_smc
bases: [../paper_path.yaml, ../step_turn.yaml]
seed: 9002
controllers: [smc]
overrides: ["robot.backend=dynamic", "controller.ke[0]=0.70", "controller.ke[1]=3.00", "controller.K[0]=0.028", "controller.K[1]=0.061"]
monte_carlo:
  samples: 8
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: "robot.dynamic.theta[0]", distribution: uniform, min: 0.2669, max: 0.8007}
    - {key: "robot.dynamic.theta[1]", distribution: uniform, min: 0.1084, max: 0.3252}
