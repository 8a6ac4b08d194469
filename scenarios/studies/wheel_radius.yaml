# STSMC against SMC and boundary-layer SMC on the Bullet robot when the wheels are not the size
# the controller and the odometry believe: the plant's radius from -4 % to +4 %.
name: wheel_radius
base: ../paper_path_bullet.yaml
seed: 11
controllers: [stsmc, smc, smc_bl]
sweeps:
  - key: parameter_errors.wheel_radius.relative
    values: [-0.04, -0.02, 0, 0.02, 0.04]
