# The README's Monte-Carlo study: STSMC against SMC on the Bullet robot behind the real firmware,
# on the paper's path, over 16 draws of what a real robot does not promise: its wheel radius
# (+-2 %), its mass (-10 .. +30 %), a sideways push of 0.2 s at 30 s (0 .. 100 N) and where it
# starts (20 cm and 10 deg either side of the paper's start). Both controllers meet the same 16 draws, so the summary
# compares them draw by draw. 32 runs, about 40 s at -j2.
name: monte_carlo
base: ../tune/bases/paper_path_bullet_push.yaml
seed: 2026
controllers: [stsmc, smc]
monte_carlo:
  samples: 16
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: parameter_errors.mass.relative, distribution: uniform, min: -0.1, max: 0.3}
    - {key: "disturbances[0].force_n[1]", distribution: uniform, min: 0, max: 100}
    - {key: robot.initial_pose.y_m, distribution: uniform, min: -0.7, max: -0.3}
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: 10, max: 30}
