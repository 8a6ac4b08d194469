# a broken robot model (tests/sim/scenario_loader_test.cpp)
name: broken
mass_kg: -1
wheel_radius_m: 0.0975
max_wheel_speed_radps: 12.3
wheel_width_m: 0.045
caster_wheel_radius_m: 0.0375
caster_swivel_behind_axle_m: 0.19
caster_trail_m: 0.026
com_behind_axle_m: 0.06
com_height_m: 0.16
body_length_m: 0.511
body_width_m: 0.381
body_height_m: 0.217
encoder_ticks_per_wheel_rev: 76600
wheel_radius: 0.1
