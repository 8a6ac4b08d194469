# As compare_small.yaml, with a check no run can meet (an RMS is never negative): it fails on
# both scenarios, the other holds.
name: python_fail
scenarios: [../../../scenarios/paper_path.yaml, ../../../scenarios/step_turn.yaml]
controllers: [stsmc, smc]
overrides: [duration_s=20, metrics.transient_s=5]
checks:
  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s
  - stsmc.rms_Lh_e_m < 0
