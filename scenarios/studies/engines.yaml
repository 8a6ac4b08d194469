# The robustness question of the paper asked of both physics engines in one command: the
# paper's path with plant errors and a push (the tune's plant, scenarios/tune/), STSMC against
# SMC, on Bullet and on MuJoCo, the same 20 draws on each. A conclusion that holds on one engine
# only is the engine's, not the controller's (docs/mujoco.md, "A conclusion on both
# engines").
name: engines
base: ../tune/bases/paper_path_bullet_push.yaml
seed: 104
controllers: [stsmc, smc]
sweeps:
  - key: robot.backend
    values: [bullet, mujoco]
monte_carlo:
  samples: 20
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: parameter_errors.mass.relative, distribution: uniform, min: -0.1, max: 0.3}
    - {key: "disturbances[0].force_n[1]", distribution: uniform, min: 0, max: 100}
