# A small compare suite for tests/python/test_compare.py: the kinematic robot only, 20 s of the
# paper's path and of the velocity profile with steps in w, well under a second. Every check
# holds.
name: python_small
scenarios: [../../../scenarios/paper_path.yaml, ../../../scenarios/step_turn.yaml]
controllers: [stsmc, smc]
overrides: [duration_s=20, metrics.transient_s=5]
checks:
  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s
  - stsmc.rms_Lh_e_m <= 0.2
