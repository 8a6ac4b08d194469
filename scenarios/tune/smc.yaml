# Conventional SMC's gains, tuned as stsmc.yaml tunes STSMC's: same runs, objective, constraint
# and budget.
name: smc
study: eval_smc.yaml
holdout: holdout_smc.yaml
parameters:
  - {key: "controller.ke[0]", min: 0.2, max: 3.0, start: 1.25}
  - {key: "controller.ke[1]", min: 0.05, max: 3.0, scale: log, start: 0.35}
  - {key: "controller.K[0]", min: 0.001, max: 1.0, scale: log, start: 0.1}
  - {key: "controller.K[1]", min: 0.001, max: 1.0, scale: log, start: 0.1}
objective: mean(rms_Lh_e_m) + 2 * std(rms_Lh_e_m) + 0.1 * mean(rms_phi_e_rad) + 0.01 * mean(tv_w_cmd_radps_per_s)
constraints:
  - max(max_Lh_e_m) <= 1.0
optimizer: {global: direct, global_evaluations: 40, local: bobyqa, local_evaluations: 30, seed: 1}
