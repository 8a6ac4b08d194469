# The study CliTest interrupts, resumes and locks: 15 Bullet runs of 25 s each (about 0.4 s of
# wall time a run), long enough for a second process to meet the first one's lock, short enough
# to finish in seconds
name: cli_study
base: ../../scenarios/paper_path_bullet.yaml
seed: 11
controllers: [stsmc, smc, smc_bl]
overrides: ["duration_s=25"]
sweeps:
  - key: parameter_errors.wheel_radius.relative
    values: [-0.04, -0.02, 0, 0.02, 0.04]
