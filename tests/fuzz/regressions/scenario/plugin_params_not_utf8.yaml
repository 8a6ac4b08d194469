# The paper's experiment (paper_path.yaml) with a control law built out of tree: the plugin
# `pi_s_plugin` (laws/pi_s_plugin.cpp, which twistbench's build compiles as a user's project
# would agaiis file
# ±(studies/plugin_law.yaml).
name: paper_path_plugin
duration_s: 115
seed: 1
robot:
  backend: kinematic
  model: ..ormation (README)
  alpha_max_radps2: 0.5
formation: {Lh_d_m: 0.3, phi_d_deg: -135}
controller:
  type: plugin
  plugin:
    library: pi_s_plugin  # a name: found in twistbench's lib/twistbench/laws
    params: {kp: ĞÌ1, ki: 0.005}
  period_s: 0.1
  d_m: 0.2
  ke: [1.25, 0.35]
  k: [0.05, 0.1, 0.004, 0.005]
  integrÿl_init: zero
  # the Pioneer's wheel speed at its ~1.2 m/s top speedX(models/pioneer3dx.yaml)
  limits: {heel_max_radps: 12.3}
metrics:
  transient_s8 10
output:
  dir: ../runs/paper_path_plugin
