# Every run lost: 1 mm of Lh_e for 1 s counts as lost here, and the reaching phase alone is
# longer. The runs fail and the checks that name them cannot be evaluated.
name: fast_lost
scenarios: [../../../scenarios/step_turn.yaml]
controllers: [stsmc, smc]
overrides: [duration_s=20, metrics.transient_s=5, limits.lost_Lh_e_m=0.001, limits.lost_after_s=1]
checks:
  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s
  - stsmc.rms_Lh_e_m <= 0.05
