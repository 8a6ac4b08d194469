# As pass.yaml, with a threshold no run can meet (an RMS is never negative): that check fails
# on both scenarios, the others hold.
name: fast_fail
scenarios: [../../../scenarios/paper_path.yaml, ../../../scenarios/step_turn.yaml]
controllers: [stsmc, smc]
checks:
  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s
  - stsmc.rms_Lh_e_m < 0
  - stsmc.rms_Lh_e_m <= 0.05
