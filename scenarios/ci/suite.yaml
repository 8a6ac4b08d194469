# The project's own CI comparison: STSMC against conventional SMC on the paper's path (ideal
# unicycle and Bullet robot) and on a velocity profile with steps in w. `twistbench compare`
# exits 1 when a check fails on any scenario; tests/CMakeLists.txt runs it under ctest.
name: ci
scenarios:
  - ../paper_path.yaml
  - ../paper_path_bullet.yaml
  - ../step_turn.yaml
controllers: [stsmc, smc]
checks:
  # the paper's claim: super twisting removes the chattering of the sign law
  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s
  - stsmc.tv_v_cmd_mps_per_s <= 0.5 * smc.tv_v_cmd_mps_per_s
  # and tracks: true formation error, after each scenario's transient
  - stsmc.rms_Lh_e_m <= 0.05
  - stsmc.rms_phi_e_rad <= 0.15
# and over draws: 12 paths the controllers were never tuned on, each check judged by a 95 %
# bootstrap interval over the paths (paired by path), not by one run
study: draws.yaml
distribution_checks:
  - stsmc.rms_Lh_e_m < smc.rms_Lh_e_m
  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s
  # and no path comes near losing the formation (3 Lh_d, limits.lost_Lh_d_ratio)
  - p95(stsmc.max_Lh_e_m) <= 0.9
