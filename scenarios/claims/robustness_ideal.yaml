# Parameter uncertainty on the ideal unicycle: the plant's wheel radius (+-3 %) and track
# (+-5 %) are not the controller's and odometry's, 12 draws, the same for every controller.
name: claims_robustness_ideal
base: ../paper_path_ideal.yaml
seed: 103
controllers: [stsmc, smc, smc_bl, fl]
monte_carlo:
  samples: 12
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.03, max: 0.03}
    - {key: parameter_errors.track.relative, distribution: uniform, min: -0.05, max: 0.05}
