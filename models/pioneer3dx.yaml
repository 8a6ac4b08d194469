# Pioneer 3-DX physical parameters, SI units (unit in every key name).
# Sources: the Webots Pioneer3dx guide and PROTO, the ROS p2os URDF, AriaCoda params/p3dx.p,
# MobileSim; where they conflict, the comment says which is used. Every key is required and > 0;
# an unknown key is an error (docs/scenario.md).
name: pioneer3dx
mass_kg: 9                       # Webots guide; p2os URDF 20-40 kg ("may be wrong") not used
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
