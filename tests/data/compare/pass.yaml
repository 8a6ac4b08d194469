# Fast compare suites for the JUnit XML and markdown test (CompareJunitXmlCountsMatchTheVerdict,
# tests/tools/compare_junit_test.py): the kinematic robot only, well under a second. Here every
# check holds.
name: fast_pass
scenarios: [../../../scenarios/paper_path.yaml, ../../../scenarios/step_turn.yaml]
controllers: [stsmc, smc]
checks:
  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s
  - stsmc.rms_Lh_e_m <= 0.05
