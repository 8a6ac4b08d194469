# durable file output (all-or-nothing writes), for the runs, the studies and the renderer; no
# sim types, so render/ may use it too
add_library(twistbench_sim_io STATIC io/atomic_file.cpp io/csv.cpp)
add_library(twistbench::sim_io ALIAS twistbench_sim_io)
target_include_directories(twistbench_sim_io PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_io PRIVATE fmt::fmt twistbench_warnings)

# sim/: one library per concern; arrows point from run/ down to the backends and scenario/,
# and from every backend down to hal/.
add_library(twistbench_sim_hal STATIC hal/robot_hardware.cpp)
add_library(twistbench::sim_hal ALIAS twistbench_sim_hal)
target_include_directories(twistbench_sim_hal PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_hal PUBLIC twistbench::controller
                      PRIVATE twistbench_warnings)

# the Pioneer's motion firmware (ramps and caps), in front of every simulated backend and
# inside the ARCOS server
add_library(twistbench_sim_firmware STATIC
  firmware/firmware_robot.cpp
  firmware/motion_firmware.cpp
)
add_library(twistbench::sim_firmware ALIAS twistbench_sim_firmware)
target_link_libraries(twistbench_sim_firmware PUBLIC twistbench::sim_hal
                      PRIVATE twistbench_warnings)

add_library(twistbench_sim_kinematic STATIC kinematic/kinematic_robot.cpp)
add_library(twistbench::sim_kinematic ALIAS twistbench_sim_kinematic)
target_link_libraries(twistbench_sim_kinematic PUBLIC twistbench::sim_hal
                      PRIVATE twistbench_warnings)

# the scenario: YAML -> plain structs; one file per disturbance type under disturbances/. The
# types are the folder's files (all but its helpers): their enum (disturbance_types.hpp) and
# their table (DisturbanceKinds()) are generated from the file names, so a new type is its file.
file(GLOB TWISTBENCH_DISTURBANCE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/scenario/disturbances/*.cpp)
set(TWISTBENCH_DISTURBANCE_HELPERS reading wrench)  # shared by the types' files, not types
set(TWISTBENCH_DISTURBANCE_ENUM "")
set(TWISTBENCH_DISTURBANCE_DECLS "")
set(TWISTBENCH_DISTURBANCE_LIST "")
foreach(source IN LISTS TWISTBENCH_DISTURBANCE_SOURCES)
  get_filename_component(type ${source} NAME_WE)
  if(type IN_LIST TWISTBENCH_DISTURBANCE_HELPERS)
    continue()
  endif()
  if(NOT type MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "${source}: a disturbance type's file is named in snake_case")
  endif()
  # gyro_scale -> GyroScale
  string(REPLACE "_" ";" words ${type})
  set(camel "")
  foreach(word IN LISTS words)
    string(SUBSTRING ${word} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${word} 1 -1 rest)
    string(APPEND camel ${first}${rest})
  endforeach()
  string(APPEND TWISTBENCH_DISTURBANCE_ENUM "  k${camel},  ///< ${type}.cpp\n")
  string(APPEND TWISTBENCH_DISTURBANCE_DECLS "const DisturbanceKind& ${camel}Kind();  // ${type}.cpp\n")
  string(APPEND TWISTBENCH_DISTURBANCE_LIST "      &${camel}Kind(),\n")
endforeach()
set(TWISTBENCH_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(scenario/disturbance_types.hpp.in
               ${TWISTBENCH_GENERATED_INCLUDE}/sim/scenario/disturbance_types.hpp @ONLY)
configure_file(scenario/disturbance_kinds.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/disturbance_kinds.cpp @ONLY)
install(FILES ${TWISTBENCH_GENERATED_INCLUDE}/sim/scenario/disturbance_types.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twistbench/sim/scenario)

add_library(twistbench_sim_scenario STATIC
  scenario/disturbance.cpp
  scenario/disturbance_loader.cpp
  ${TWISTBENCH_DISTURBANCE_SOURCES}
  ${CMAKE_CURRENT_BINARY_DIR}/generated/disturbance_kinds.cpp
  scenario/make_reference.cpp
  scenario/reference_csv.cpp
  scenario/scenario_loader.cpp
  scenario/yaml_tree.cpp
)
add_library(twistbench::sim_scenario ALIAS twistbench_sim_scenario)
target_include_directories(twistbench_sim_scenario PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<BUILD_INTERFACE:${TWISTBENCH_GENERATED_INCLUDE}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_scenario PUBLIC twistbench::controller twistbench::sim_firmware
                      PRIVATE twistbench::sim_io yaml-cpp fmt::fmt twistbench_warnings)

add_library(twistbench_sim_run STATIC
  run/backends.cpp
  run/disturbed_robot.cpp
  run/runner.cpp
  run/recorder.cpp
)
add_library(twistbench::sim_run ALIAS twistbench_sim_run)
target_link_libraries(twistbench_sim_run
  PUBLIC twistbench::sim_scenario twistbench::sim_hal twistbench::sim_firmware twistbench::sim_io
         twistbench::sim_kinematic
         twistbench::sim_bullet twistbench::sim_mujoco
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt twistbench_warnings)

# what every physics engine's robot shares and no engine's type appears in: the drive train
# (velocity loop, motor, gearbox) and the sensors (encoders, gyro)
add_library(twistbench_sim_plant STATIC
  plant/drive_train.cpp
  plant/plant_bodies.cpp
  plant/plant_sensors.cpp
)
add_library(twistbench::sim_plant ALIAS twistbench_sim_plant)
target_include_directories(twistbench_sim_plant PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_plant PUBLIC twistbench::sim_hal twistbench::sim_scenario
                      PRIVATE twistbench_warnings)

# the Bullet Pioneer 3-DX; Bullet stays private to this target
add_library(twistbench_sim_bullet STATIC
  bullet/bullet_robot.cpp
)
add_library(twistbench::sim_bullet ALIAS twistbench_sim_bullet)
target_link_libraries(twistbench_sim_bullet PUBLIC twistbench::sim_plant
                      PRIVATE PkgConfig::BULLET twistbench_warnings)

# the Pioneer 3-DX in MuJoCo (Debian libmujoco-dev 2.2.2), built as an MJCF in memory from the
# same model file; MuJoCo stays private to this target
add_library(twistbench_sim_mujoco STATIC
  mujoco/mujoco_robot.cpp
)
add_library(twistbench::sim_mujoco ALIAS twistbench_sim_mujoco)
target_link_libraries(twistbench_sim_mujoco PUBLIC twistbench::sim_plant
                      PRIVATE mujoco::mujoco fmt::fmt twistbench_warnings)

# studies: batch runs, sweeps, Monte-Carlo, shards, merge, compare, tune
add_library(twistbench_sim_study STATIC
  study/batch.cpp
  study/compare.cpp
  study/journal.cpp
  study/pool.cpp
  study/study.cpp
  study/tune.cpp
)
add_library(twistbench::sim_study ALIAS twistbench_sim_study)
target_link_libraries(twistbench_sim_study PUBLIC twistbench::sim_run
                      PRIVATE PkgConfig::NLOPT nlohmann_json::nlohmann_json fmt::fmt
                              Threads::Threads twistbench_warnings)

# ARCOS, the Pioneer's protocol: packets, the robot side (`twistbench serve`) and the client
# HAL backend (`robot.backend: arcos`); POSIX sockets, no threads of its own
add_library(twistbench_sim_arcos STATIC
  arcos/arcos_robot.cpp
  arcos/arcos_server.cpp
  arcos/firmware.cpp
  arcos/packet.cpp
  arcos/sip.cpp
)
add_library(twistbench::sim_arcos ALIAS twistbench_sim_arcos)
target_link_libraries(twistbench_sim_arcos PUBLIC twistbench::sim_hal twistbench::sim_firmware
                      Threads::Threads
                      PRIVATE twistbench_warnings)
target_link_libraries(twistbench_sim_run PUBLIC twistbench::sim_arcos)

# a run's pictures: snapshot scenes built from its recorded rows and drawn by render/ (which
# never sees sim types: the arrow points from here to it), and the plot scripts run as child
# processes. The only sim library that sees render/.
add_library(twistbench_sim_outputs STATIC
  outputs/plots.cpp
  outputs/snapshots.cpp
)
add_library(twistbench::sim_outputs ALIAS twistbench_sim_outputs)
target_link_libraries(twistbench_sim_outputs PUBLIC twistbench::sim_run twistbench::render
                      PRIVATE twistbench::sim_io fmt::fmt twistbench_warnings)

# the report's page (`twistbench report`): from a folder's files, without the renderer
add_library(twistbench_sim_report STATIC outputs/report.cpp)
add_library(twistbench::sim_report ALIAS twistbench_sim_report)
target_link_libraries(twistbench_sim_report PUBLIC twistbench::sim_study
                      PRIVATE twistbench::sim_io nlohmann_json::nlohmann_json fmt::fmt
                              twistbench_warnings)
