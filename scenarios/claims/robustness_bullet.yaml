# Parameter uncertainty and an external disturbance on the Bullet robot with the real firmware:
# the wheel radius (+-2 %), the mass (-10 .. +30 %) and a sideways push of 0.2 s at 30 s
# (0 .. 100 N), 12 draws, the same for every controller (the tune's plant, scenarios/tune/).
name: claims_robustness_bullet
base: ../tune/bases/paper_path_bullet_push.yaml
seed: 104
controllers: [stsmc, smc, smc_bl, fl]
monte_carlo:
  samples: 12
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: parameter_errors.mass.relative, distribution: uniform, min: -0.1, max: 0.3}
    - {key: "disturbances[0].force_n[1]", distribution: uniform, min: 0, max: 100}
