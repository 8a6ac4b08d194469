# The runs every candidate of smc.yaml makes: 8 draws of the plant's wheel radius (+-2 %), its
# mass (-10 .. +30 %) and the push (0 .. 100 N sideways for 0.2 s; at 134 N the
# robot slid more than 1 m off for 5 s, lost, with each of the 28 STSMC gain sets a first tune
# tried). The seed fixes the draws: every candidate meets the same 8 robots and pushes (common
# random numbers).
name: eval_smc
base: bases/paper_path_bullet_push.yaml
seed: 2027
controllers: [smc]
monte_carlo:
  samples: 8
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: parameter_errors.mass.relative, distribution: uniform, min: -0.1, max: 0.3}
    - {key: "disturbances[0].force_n[1]", distribution: uniform, min: 0, max: 100}
