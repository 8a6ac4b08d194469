# the paper's ideal unicycle (eq. 1): wheels follow their commands at once, no slip, no inertia
twistbench_add_backend(kinematic
  WORDS simulated
  RATE_HZ firmware
  DOC "the unicycle of eq. (1)"
  SOURCES kinematic_robot.cpp
)
