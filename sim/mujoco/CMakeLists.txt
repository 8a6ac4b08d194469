# the Pioneer 3-DX in MuJoCo (Debian libmujoco-dev 2.2.2), built as an MJCF in memory from the
# same model file; MuJoCo stays private to this target
twistbench_add_backend(mujoco
  WORDS simulated engine
  RATE_HZ 2000
  DOC "the same Pioneer in MuJoCo ([mujoco.md](mujoco.md))"
  SOURCES mujoco_robot.cpp
  LINK PUBLIC twistbench::sim_plant PRIVATE mujoco::mujoco fmt::fmt
)
