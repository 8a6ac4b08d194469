# eval_smc.yaml on other seeds and a second path: 8 robots and pushes the tune never saw, on the
# paper's path and on a step into a turn (bases/step_turn_bullet_push.yaml), to tell tuned gains
# from gains fitted to 8 draws of one path.
name: holdout_smc
bases: [bases/paper_path_bullet_push.yaml, bases/step_turn_bullet_push.yaml]
seed: 9001
controllers: [smc]
monte_carlo:
  samples: 8
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: parameter_errors.mass.relative, distribution: uniform, min: -0.1, max: 0.3}
    - {key: "disturbances[0].force_n[1]", distribution: uniform, min: 0, max: 100}
