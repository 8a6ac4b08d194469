# A control law built out of tree beside the built-in ones: the plugin pi_s_plugin
# (laws/pi_s_plugin.cpp, proportional-integral on s) against STSMC and SMC on the paper's path,
# over the draws of python_law.yaml (the same seed): its rows are the Python law's, to the bit.
# 24 runs, in twistbench's own process.
name: plugin_law
base: ../paper_path_plugin.yaml
seed: 2026
controllers: [stsmc, smc, plugin]
monte_carlo:
  samples: 8
  parameters:
    - {key: parameter_errors.wheel_radius.relative, distribution: uniform, min: -0.02, max: 0.02}
    - {key: robot.initial_pose.y_m, distribution: uniform, min: -0.7, max: -0.3}
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: 10, max: 30}
