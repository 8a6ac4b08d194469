# Parameter uncertainty on the identified velocity response (robot.backend: dynamic): the plant's
# wheel radius (+-3 %) and track (+-5 %) are not the controller's and odometry's, and its time
# constants are drawn about the published ones (th1, th2 from 0.5 to 1.5 times theirs), 12
# draws, the same for every controller. tools/paper_claims.py, section 9.
name: claims_robustness_dynamic
base: ../paper_path.yaml
seed: 110
controllers: [stsmc, smc, smc_bl, fl]
overrides: ["robot.backend=dynamic"]
monte_carlo:
  samples: 12
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.03, max: 0.03}
    - {key: parameter_errors.track.relative, distribution: uniform, min: -0.05, max: 0.05}
    - {key: "robot.dynamic.theta[0]", distribution: uniform, min: 0.2669, max: 0.8007}
    - {key: "robot.dynamic.theta[1]", distribution: uniform, min: 0.1084, max: 0.3252}
