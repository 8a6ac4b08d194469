# the Bullet Pioneer 3-DX; Bullet stays private to this target
twistbench_add_backend(bullet
  WORDS simulated engine
  RATE_HZ 1600
  DOC "the Bullet rigid-body Pioneer ([bullet.md](bullet.md))"
  SOURCES bullet_robot.cpp
  LINK PUBLIC twistbench::sim_plant PRIVATE PkgConfig::BULLET
)
