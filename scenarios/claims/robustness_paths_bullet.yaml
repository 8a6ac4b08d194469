# Claim 3 over paths on the Bullet robot with the real firmware: the draws of
# robustness_bullet.yaml (wheel radius +-2 %, mass -10 .. +30 %, a push of 0 .. 100 N for 0.2 s
# at 30 s) on paths drawn from the three families, 4 per family, each with its own path, plant
# error and push. Paired by draw, stratified by family.
name: claims_robustness_paths_bullet
base: bases/path_family_bullet_push.yaml
seed: 108
controllers: [stsmc, smc]
sweeps:
  - key: reference.path_family.family
    values: [turns, lane_change, figure_eight]
monte_carlo:
  samples: 4
  parameters:
    - {key: reference.path_family.path_seed, distribution: uniform_integer, min: 100, max: 100000}
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: parameter_errors.mass.relative, distribution: uniform, min: -0.1, max: 0.3}
    - {key: "disturbances[0].force_n[1]", distribution: uniform, min: 0, max: 100}
