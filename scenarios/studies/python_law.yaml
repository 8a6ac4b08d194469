# A control law written in Python beside the built-in ones: laws/pi_s.py (proportional-integral
# on s) against STSMC and SMC on the paper's path, over 8 draws of the start (20 cm and 10 deg
# either side of the paper's) and of the wheel radius (+-2 %). The three laws meet the same draws,
# so the summary compares them draw by draw. 24 runs; each Python run has a process of its own.
name: python_law
base: ../paper_path_python.yaml
seed: 2026
controllers: [stsmc, smc, python]
monte_carlo:
  samples: 8
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: robot.initial_pose.y_m, distribution: uniform, min: -0.7, max: -0.3}
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: 10, max: 30}
