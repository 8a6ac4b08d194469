# initial_pose.yaml on line_study_slow.yaml (for the kill -9 test of tests/tools/cli_test.cpp).
# Tune the start of the ideal unicycle on a straight line (line_ideal.yaml): the errors' RMS is
# zero at the formation point (-0.412132, -0.212132) and grows away from it, so that is where
# the tune must end (tests/study/tune_test.cpp).
name: initial_pose_slow
study: line_study_slow.yaml
parameters:
  - {key: robot.initial_pose.x_m, min: -1.0, max: 0.2}
  - {key: robot.initial_pose.y_m, min: -0.8, max: 0.4}
objective: mean(rms_Lh_e_m) + 0.3 * mean(rms_phi_e_rad)
optimizer: {global: crs2, global_evaluations: 40, local: bobyqa, local_evaluations: 60, seed: 1}
