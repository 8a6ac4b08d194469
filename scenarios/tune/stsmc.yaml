# STSMC's gains for the paper's path on the Bullet robot with the real firmware, under wheel
# radius and mass errors and a push (eval_stsmc.yaml), checked on held-out draws
# (holdout_stsmc.yaml). smc.yaml tunes SMC with the same objective, constraint and budget, so
# the README's STSMC-against-SMC verdict is made between equally tuned controllers.
name: stsmc
study: eval_stsmc.yaml
holdout: holdout_stsmc.yaml
parameters:
  - {key: "controller.ke[0]", min: 0.2, max: 3.0, start: 1.25}
  - {key: "controller.ke[1]", min: 0.05, max: 3.0, scale: log, start: 0.35}
  - {key: "controller.k[0]", min: 0.001, max: 1.0, scale: log, start: 0.05}
  - {key: "controller.k[1]", min: 0.001, max: 1.0, scale: log, start: 0.1}
  - {key: "controller.k[2]", min: 0.0001, max: 0.1, scale: log, start: 0.004}
  - {key: "controller.k[3]", min: 0.0001, max: 0.1, scale: log, start: 0.005}
# the formation error, its spread over the draws, the heading error, and a price on chattering
objective: mean(rms_Lh_e_m) + 2 * std(rms_Lh_e_m) + 0.1 * mean(rms_phi_e_rad) + 0.01 * mean(tv_w_cmd_radps_per_s)
constraints:
  - max(max_Lh_e_m) <= 1.0
optimizer: {global: direct, global_evaluations: 40, local: bobyqa, local_evaluations: 30, seed: 1}
