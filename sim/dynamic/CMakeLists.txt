# De La Cruz and Carelli's velocity model, identified on real Pioneer 3-DX robots: a first-order
# lag on v and on w with their coupling, the unicycle's pose (docs/identify.md)
twistbench_add_backend(dynamic
  WORDS simulated
  RATE_HZ firmware
  DOC "the velocity response identified on real Pioneer 3-DX robots ([identify.md](identify.md))"
  SOURCES dynamic_robot.cpp
)
