# ARCOS, the Pioneer's protocol: packets, the robot side (`twistbench serve`) and the client
# HAL backend (`robot.backend: arcos`); POSIX sockets, no threads of its own
twistbench_add_backend(arcos
  DOC "a robot (or `twistbench serve`, MobileSim) over ARCOS ([arcos.md](arcos.md))"
  SOURCES arcos_robot.cpp arcos_server.cpp firmware.cpp packet.cpp sip.cpp
  LINK PUBLIC twistbench::sim_firmware Threads::Threads
)
