# Claim 3 over paths: the parameter errors of robustness_ideal.yaml (wheel radius +-3 %, track
# +-5 %) on paths drawn from the three families (4 per family, each with its own path and plant
# error), the unicycle behind the real firmware. Paired by draw, stratified by family.
name: claims_robustness_paths_kinematic
base: ../path_family.yaml
seed: 107
controllers: [stsmc, smc, smc_bl, fl]
sweeps:
  - key: reference.path_family.family
    values: [turns, lane_change, figure_eight]
monte_carlo:
  samples: 4
  parameters:
    - {key: reference.path_family.path_seed, distribution: uniform_integer, min: 100, max: 100000}
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.03, max: 0.03}
    - {key: parameter_errors.track.relative, distribution: uniform, min: -0.05, max: 0.05}
