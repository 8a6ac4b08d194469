# the Pioneer 3-DX model with a total mass below its wheels' and caster's (refused)
# Pioneer 3-DX physical parameters, SI units (unit in every key name).
# Sources: the Webots Pioneer3dx guide and PROTO, the ROS p2os URDF, AriaCoda params/p3dx.p,
# MobileSim; where they conflict, the comment says which is used. Every key is required and > 0;
# an unknown key is an error (docs/scenario.md).
name: pioneer3dx
mass_kg: 1
wheel_radius_m: 0.0975           # Webots (195 mm diameter); p2os collision radius 0.09
track_m: 0.33                    # wheel centre to centre, Webots; p2os 0.316; ARIA DiffConvFactor implies 0.357 (effective)
max_wheel_speed_radps: 12.3      # Webots (about 1.2 m/s); ARIA caps 2.2 m/s, MobileSim 1.0 m/s
wheel_width_m: 0.045             # assumption: middle of the 0.04-0.05 m given by p2os and Webots
caster_wheel_radius_m: 0.0375    # p2os, Webots
caster_swivel_behind_axle_m: 0.19   # p2os, Webots (about)
caster_trail_m: 0.026            # p2os, Webots (about)
com_behind_axle_m: 0.06          # Webots PROTO (about); p2os 0.045
com_height_m: 0.16               # Webots PROTO (about); p2os 0.148
body_length_m: 0.511             # ARIA p3dx.p footprint (0.210 front, 0.301 rear of the axle); Webots 0.485
body_width_m: 0.381              # ARIA p3dx.p body width, Webots; footprint with wheels 0.425
body_height_m: 0.217             # Webots body box
encoder_ticks_per_wheel_rev: 76600  # assumption, unverified: 500 ticks/motor rev (Webots guide) x 38.3:1 gear x 4 (quadrature)

# --- masses (the chassis gets mass_kg less both wheels and the caster) ---
wheel_mass_kg: 0.5               # assumption: p2os/Webots give 0.5-1 kg; a 195 mm rubber tyre on a plastic hub
caster_mass_kg: 0.2              # assumption: small caster wheel and swivel fork

# --- contact with the floor (floor coefficient 1, so these are the pair's coefficients) ---
wheel_friction: 0.9              # assumption: rubber tyre on indoor floor, along the rolling direction
wheel_lateral_friction: 0.9      # assumption: same rubber along the axle (isotropic tyre)
# the tyre's rolling loss (coefficient ~0.01: ~0.04 N m per wheel) is folded into
# drive_coulomb_friction_nm: Bullet's rolling-friction rows would cost 12 % of each step
wheel_rolling_friction_m: 0
caster_friction: 0.5             # assumption: hard caster tyre
# Bullet's rolling friction on the caster ball also resists its spin about the vertical, which
# steers the robot (1 deg of heading drift in 10 s straight): the caster's small rolling loss is
# left to the drive friction instead
caster_rolling_friction_m: 0

# --- drive train per wheel. No public datasheet gives motor constants, gear ratio or stall
# current: they are derived here from what is known, and are assumptions.
gear_ratio: 38.3                 # commonly quoted for the Pioneer 3 motors (unverified)
battery_voltage_v: 12            # p2os, MobileSim (12 V nominal)
# k_t = k_e chosen so that the ideal no-load wheel speed V / (k_e G) = 12 / (0.025 * 38.3)
# = 12.5 rad/s, which with the friction below settles at about 12.2 rad/s (1.19 m/s): the
# ~1.2 m/s top speed (Webots)
motor_torque_constant_nm_per_a: 0.025
# R chosen so that the stall torque at the wheel G k_t V / R = 38.3 * 0.025 * 12 / 2.3 = 5.0 N m,
# the wheel-torque limit other simulators use (p2os Gazebo plugin)
motor_resistance_ohm: 2.3
motor_current_limit_a: 5.2       # the stall current V / R: the driver never exceeds the 5 N m stall torque
# assumption: typical of a 12 V brushed motor of ~40 mm diameter; through the gear it adds
# 6e-6 * 38.3^2 = 0.0088 kg m^2 to each wheel's inertia about its axle (3.7 times the tyre's own)
motor_rotor_inertia_kgm2: 6e-6
drive_viscous_friction_nm_per_radps: 0.005  # assumption: gearbox and bearing losses at the wheel
drive_coulomb_friction_nm: 0.08             # assumption: gearbox ~0.04 N m plus the tyre's rolling loss ~0.04 N m
# firmware velocity loop (PI on each wheel's speed; the defaults of TransKP/KI are not public):
# kp = 5 V per rad/s gives ~20 ms response with the robot's inertia; ki removes the steady error
velocity_loop_kp_v_per_radps: 5
velocity_loop_ki_v_per_rad: 50

# --- the velocity response identified on real Pioneer 3-DX robots (robot.backend: dynamic):
# De La Cruz and Carelli's model, dv/dt = (th3/th1) w^2 - (th4/th1) v + v_ref/th1,
# dw/dt = -(th5/th2) v w - (th6/th2) w + w_ref/th2, from commands sent through each robot's own
# firmware. Two published sets, as the UFES AuRoRA platform ships them:
#   Pioneer 3-DX:              [0.5338, 0.2168, -0.0134, 0.9560, -0.0843, 1.0590]
#   Pioneer 3-DX with a laser: [0.2604, 0.2509, -0.0005, 0.9965, 0.0026, 1.0768]
# The first is used: this model carries no laser (9 kg). Time constants th1/th4 = 0.56 s for
# v, th2/th6 = 0.20 s for w; steady-state gains 1/th4 = 1.05, 1/th6 = 0.94.
dynamic_theta: [0.5338, 0.2168, -0.0134, 0.9560, -0.0843, 1.0590]

# --- the motion firmware (ARCOS): set-point ramps and caps, applied on every backend unless a
# scenario says `robot.firmware: ideal` (sim/firmware/). ARIA's params/p3dx.p sets all six to 0,
# "the parameters from robot flash will be used"; the P3-DX's flash defaults were not found in
# a public source, so these are MobileSim's p3dx (the simulator the paper used), which agree
# with the Pioneer 3 ARCOS defaults published for the P3-AT where both give a value.
trans_accel_mps2: 0.3            # TransAccel: MobileSim p3dx accel 0.3 m/s^2; ARCOS P3-AT 300 mm/s^2
trans_decel_mps2: 0.3            # TransDecel: ARCOS P3-AT 300 mm/s^2 and MobileSim's CONFIG 300 (its Stage model brakes at 0.6)
rot_accel_radps2: 1.745          # RotAccel: 100 deg/s^2 (MobileSim p3dx 1.74 rad/s^2; ARCOS P3-AT 100)
rot_decel_radps2: 1.745          # RotDecel: 100 deg/s^2 (MobileSim p3dx, ARCOS P3-AT)
trans_vel_max_mps: 1.0           # TransVelMax: MobileSim p3dx max_speed 1.0 m/s (ARCOS P3-AT 750 mm/s; absolute 2.2 m/s)
rot_vel_max_radps: 1.745         # RotVelMax: 100 deg/s (MobileSim p3dx max_speed 1.74 rad/s; ARCOS P3-AT 100 deg/s)
# assumption: ARCOS updates its odometry every 5 ms (ARCOS README); its servo period is not
# published, so the ramps advance every 5 ms too (MobileSim ramps once per 100 ms update)
firmware_cycle_s: 0.005
