# durable file output (all-or-nothing writes), for the runs, the studies and the renderer; no
# sim types, so render/ may use it too
add_library(twistbench_sim_io STATIC io/atomic_file.cpp io/csv.cpp io/escape.cpp
                                     io/read_file.cpp)
add_library(twistbench::sim_io ALIAS twistbench_sim_io)
target_include_directories(twistbench_sim_io PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_io PRIVATE fmt::fmt twistbench_warnings)

# sim/: one library per concern; arrows point from run/ down to the loader and the backends,
# and from every backend down to hal/, disturbances/ and scenario/ (its factory reads the
# Scenario's structs; no backend links the loader).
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

# the backends: each folder with a backend.cpp is one (its robot, its factory in backend.cpp),
# and its CMakeLists.txt makes its library with twistbench_add_backend(), which also gives its
# row of the loader's table. BackendType, kBackendTraits (sim/scenario/backend_types.hpp) and
# the runner's factories (FactoryOf) are generated from the folders, in name order, so a new
# backend is its folder.
#
#   twistbench_add_backend(<name> WORDS <words...> DOC <one line> SOURCES <files...>
#                          LINK <PUBLIC|PRIVATE targets...>)
#
# The folder's config.cpp fills the backend's own config from the scenario
# (`std::any <Name>ConfigOf(const Scenario&, const RobotModel& plant_model)`); it is compiled
# into the runner's library, so the backend's library never sees a Scenario.
# The name is the folder's; WORDS besides it: `simulated` (the runner steps a model of the
# robot), `engine` (that model has bodies and contacts); DOC is its line of `robot.backend` in
# docs/scenario.md; SOURCES are its files but backend.cpp, which is added; LINK is what
# target_link_libraries takes, in its keyword form (PUBLIC, PRIVATE).
function(twistbench_add_backend name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "DOC;RATE_HZ" "WORDS;SOURCES;LINK")
  twistbench_entry_name(${name} "${CMAKE_CURRENT_SOURCE_DIR} (a backend)" camel)
  if(name MATCHES "^(simulated|engine)$")
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}: a backend is not named ${name}, a word "
            "of the backends' table")
  endif()
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  if(NOT folder STREQUAL name)
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}: the backend of folder ${folder} is named ${name}")
  endif()
  foreach(word IN LISTS arg_WORDS)
    if(NOT word MATCHES "^(simulated|engine)$")
      message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}: backend ${name}: unknown word ${word} (simulated, engine)")
    endif()
  endforeach()
  if(NOT arg_DOC OR arg_DOC MATCHES "[\"\\\\]")
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}: backend ${name}: a DOC without quotes or backslashes")
  endif()
  # RATE_HZ: the physics rate a scenario gets when it names none (the convergence study's
  # cheapest within the defaults' tolerance), or `firmware`: the model's firmware cycle (for a
  # plant without contacts, whose wheels change only at the cycle); none: kDefaultPhysicsRateHz
  if(NOT arg_RATE_HZ)
    set(arg_RATE_HZ kDefaultPhysicsRateHz)
  elseif(arg_RATE_HZ STREQUAL "firmware")
    set(arg_RATE_HZ 0)
  elseif(NOT arg_RATE_HZ MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}: backend ${name}: RATE_HZ is a whole number "
            "of Hz or `firmware` (got ${arg_RATE_HZ})")
  endif()
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/config.cpp)
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}: backend ${name} needs its config.cpp "
            "(${camel}ConfigOf: its own config from the scenario)")
  endif()
  add_library(twistbench_sim_${name} STATIC ${arg_SOURCES} backend.cpp)
  add_library(twistbench::sim_${name} ALIAS twistbench_sim_${name})
  target_link_libraries(twistbench_sim_${name} ${arg_LINK})
  target_link_libraries(twistbench_sim_${name} PUBLIC twistbench::sim_hal
                        PRIVATE twistbench::sim_disturbances twistbench_warnings)
  set_property(GLOBAL APPEND PROPERTY TWISTBENCH_BACKENDS ${name})
  set_property(GLOBAL APPEND PROPERTY TWISTBENCH_BACKEND_CONFIG_SOURCES
               ${CMAKE_CURRENT_SOURCE_DIR}/config.cpp)
  set_property(GLOBAL PROPERTY TWISTBENCH_BACKEND_${name}_WORDS "${arg_WORDS}")
  set_property(GLOBAL PROPERTY TWISTBENCH_BACKEND_${name}_DOC "${arg_DOC}")
  set_property(GLOBAL PROPERTY TWISTBENCH_BACKEND_${name}_RATE_HZ "${arg_RATE_HZ}")
endfunction()

file(GLOB TWISTBENCH_BACKEND_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/backend.cpp)
list(SORT TWISTBENCH_BACKEND_FILES)
foreach(file IN LISTS TWISTBENCH_BACKEND_FILES)
  get_filename_component(folder ${file} DIRECTORY)
  add_subdirectory(${folder})
endforeach()
get_property(TWISTBENCH_BACKENDS GLOBAL PROPERTY TWISTBENCH_BACKENDS)
set(TWISTBENCH_BACKEND_ENUM "")
set(TWISTBENCH_BACKEND_ROWS "")
set(TWISTBENCH_BACKEND_CHOICES "")
set(TWISTBENCH_BACKEND_DOC "")
set(TWISTBENCH_BACKEND_DECLS "")
set(TWISTBENCH_BACKEND_LIST "")
set(TWISTBENCH_BACKEND_LIBRARIES "")
foreach(name IN LISTS TWISTBENCH_BACKENDS)
  get_property(words GLOBAL PROPERTY TWISTBENCH_BACKEND_${name}_WORDS)
  get_property(doc GLOBAL PROPERTY TWISTBENCH_BACKEND_${name}_DOC)
  get_property(rate_hz GLOBAL PROPERTY TWISTBENCH_BACKEND_${name}_RATE_HZ)
  twistbench_entry_name(${name} "sim/${name}" camel)
  set(simulated false)
  set(engine false)
  if("simulated" IN_LIST words)
    set(simulated true)
  endif()
  if("engine" IN_LIST words)
    set(engine true)
  endif()
  string(APPEND TWISTBENCH_BACKEND_ENUM "  k${camel},  ///< sim/${name}/\n")
  string(APPEND TWISTBENCH_BACKEND_ROWS
         "    {BackendType::k${camel}, \"${name}\", ${simulated}, ${engine}, ${rate_hz},\n     \"${doc}\"},\n")
  if(TWISTBENCH_BACKEND_CHOICES)
    string(APPEND TWISTBENCH_BACKEND_CHOICES " | ")
    string(APPEND TWISTBENCH_BACKEND_DOC "; ")
  endif()
  string(APPEND TWISTBENCH_BACKEND_CHOICES "`${name}`")
  string(APPEND TWISTBENCH_BACKEND_DOC "`${name}`: ${doc}")
  string(APPEND TWISTBENCH_BACKEND_DECLS
         "const BackendFactory& ${camel}Backend();  // sim/${name}/backend.cpp\n"
         "std::any ${camel}ConfigOf(const Scenario& scenario, const RobotModel& plant_model);"
         "  // sim/${name}/config.cpp\n")
  string(APPEND TWISTBENCH_BACKEND_LIST "      Binding{&${camel}Backend(), ${camel}ConfigOf},\n")
  list(APPEND TWISTBENCH_BACKEND_LIBRARIES twistbench::sim_${name})
endforeach()
twistbench_generate_table(sim/scenario/backend_types.hpp.in sim/run/backend_factories.cpp.in)


# The scenario, cut along its seams; each arrow points down:
#   loader/        YAML text -> the scenario (the only library that sees yaml-cpp)
#   disturbances/  what each disturbance type reads and does, one file per type
#   config/        the config tree and its strict readers, with no YAML library
#   scenario/      the scenario as plain structs, their schema and the backend table: data that
#                  links nothing but controller
# The disturbance types are the files of disturbances/ (all but its helpers): their enum
# (sim/scenario/disturbance_types.hpp) and their table (DisturbanceKinds()) are generated from the
# file names, so a new type is its file.
file(GLOB TWISTBENCH_DISTURBANCE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/disturbances/*.cpp)
set(TWISTBENCH_DISTURBANCE_HELPERS reading registry wrench)  # shared by the types' files, not types
set(TWISTBENCH_DISTURBANCE_ENUM "")
set(TWISTBENCH_DISTURBANCE_DECLS "")
set(TWISTBENCH_DISTURBANCE_LIST "")
foreach(source IN LISTS TWISTBENCH_DISTURBANCE_SOURCES)
  get_filename_component(type ${source} NAME_WE)
  if(type IN_LIST TWISTBENCH_DISTURBANCE_HELPERS)
    continue()
  endif()
  twistbench_entry_name(${type} "${source} (a disturbance type)" camel)
  string(APPEND TWISTBENCH_DISTURBANCE_ENUM "  k${camel},  ///< ${type}.cpp\n")
  string(APPEND TWISTBENCH_DISTURBANCE_DECLS "const DisturbanceKind& ${camel}Kind();  // ${type}.cpp\n")
  string(APPEND TWISTBENCH_DISTURBANCE_LIST "      &${camel}Kind(),\n")
endforeach()
twistbench_generate_table(sim/scenario/disturbance_types.hpp.in
                          sim/disturbances/disturbance_kinds.cpp.in)

add_library(twistbench_sim_scenario STATIC scenario/make_reference.cpp)
add_library(twistbench::sim_scenario ALIAS twistbench_sim_scenario)
target_include_directories(twistbench_sim_scenario PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<BUILD_INTERFACE:${TWISTBENCH_GENERATED_INCLUDE}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_scenario PUBLIC twistbench::controller
                      PRIVATE twistbench_warnings)

add_library(twistbench_sim_config STATIC config/config_tree.cpp)
add_library(twistbench::sim_config ALIAS twistbench_sim_config)
target_link_libraries(twistbench_sim_config PUBLIC twistbench::sim_scenario twistbench::sim_io fmt::fmt
                      PRIVATE twistbench_warnings)

add_library(twistbench_sim_disturbances STATIC
  ${TWISTBENCH_DISTURBANCE_SOURCES}
  ${TWISTBENCH_GENERATED_INCLUDE}/disturbance_kinds.cpp
)
add_library(twistbench::sim_disturbances ALIAS twistbench_sim_disturbances)
target_link_libraries(twistbench_sim_disturbances PUBLIC twistbench::sim_config
                      PRIVATE twistbench_warnings)

# the control laws from outside the build: a class in a Python file, run in a Python process of
# its own per run, whose host script (laws/law_host.py) is compiled in as text; a plugin, a
# shared library of the ABI of laws/law_plugin.hpp loaded at run time. The loader reads them
# (a plugin of another ABI is refused at load)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/laws/law_host.py)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/laws/law_host.py TWISTBENCH_LAW_HOST)
configure_file(laws/law_host.cpp.in ${TWISTBENCH_GENERATED_INCLUDE}/law_host.cpp @ONLY)
add_library(twistbench_sim_laws STATIC laws/external_law.cpp laws/plugin_law.cpp laws/python_law.cpp
            ${TWISTBENCH_GENERATED_INCLUDE}/law_host.cpp)
add_library(twistbench::sim_laws ALIAS twistbench_sim_laws)
target_link_libraries(twistbench_sim_laws PUBLIC twistbench::sim_scenario twistbench::law_plugin
                      ${CMAKE_DL_LIBS} PRIVATE fmt::fmt twistbench_warnings)
# where twistbench looks for a plugin named without a /, relative to its binary's folder's parent
# (the build tree is laid out as the installed package)
target_compile_definitions(twistbench_sim_laws PRIVATE
  TWISTBENCH_LAW_PLUGIN_DIR="${TWISTBENCH_LAW_PLUGIN_DIR}")
# what a plugin compiles against: the ABI's header, and nlohmann-json for its params
add_library(twistbench_law_plugin INTERFACE)
add_library(twistbench::law_plugin ALIAS twistbench_law_plugin)
target_include_directories(twistbench_law_plugin INTERFACE $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_law_plugin INTERFACE nlohmann_json::nlohmann_json)

add_library(twistbench_sim_loader STATIC
  loader/disturbance_loader.cpp
  loader/reference_csv.cpp
  loader/scenario_loader.cpp
  loader/yaml_tree.cpp
)
add_library(twistbench::sim_loader ALIAS twistbench_sim_loader)
target_link_libraries(twistbench_sim_loader PUBLIC twistbench::sim_disturbances
                      PRIVATE twistbench::sim_laws twistbench::sim_io yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
                              twistbench_warnings)

# each backend's config.cpp (its own config from the scenario) is the runner's: the backend's
# library never sees a Scenario
get_property(TWISTBENCH_BACKEND_CONFIG_SOURCES GLOBAL PROPERTY TWISTBENCH_BACKEND_CONFIG_SOURCES)
add_library(twistbench_sim_run STATIC
  ${TWISTBENCH_BACKEND_CONFIG_SOURCES}
  run/backends.cpp
  ${TWISTBENCH_GENERATED_INCLUDE}/backend_factories.cpp
  run/disturbed_robot.cpp
  run/runner.cpp
  run/recorder.cpp
)
add_library(twistbench::sim_run ALIAS twistbench_sim_run)
target_link_libraries(twistbench_sim_run
  PUBLIC twistbench::sim_loader twistbench::sim_hal twistbench::sim_firmware twistbench::sim_io
         twistbench::sim_laws
         ${TWISTBENCH_BACKEND_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt twistbench_warnings)

# what every physics engine's robot shares and no engine's type appears in: the drive train
# (velocity loop, motor, gearbox) and the sensors (encoders, gyro)
add_library(twistbench_sim_plant STATIC
  plant/drive_train.cpp
  plant/plant_bodies.cpp
  plant/plant_config.cpp
  plant/plant_sensors.cpp
)
add_library(twistbench::sim_plant ALIAS twistbench_sim_plant)
target_include_directories(twistbench_sim_plant PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_plant PUBLIC twistbench::sim_hal twistbench::sim_disturbances
                      PRIVATE twistbench_warnings)

# studies: batch runs, sweeps, Monte-Carlo, shards, merge, compare, tune
add_library(twistbench_sim_study STATIC
  study/batch.cpp
  study/compare.cpp
  study/expression.cpp
  study/journal.cpp
  study/paired_stats.cpp
  study/pool.cpp
  study/study.cpp
  study/tune.cpp
)
add_library(twistbench::sim_study ALIAS twistbench_sim_study)
target_link_libraries(twistbench_sim_study PUBLIC twistbench::sim_run
                      PRIVATE PkgConfig::NLOPT nlohmann_json::nlohmann_json fmt::fmt Boost::headers
                              Threads::Threads twistbench_warnings)

# identification of the velocity response from a run's log.csv (`twistbench identify`):
# Eigen's least squares
add_library(twistbench_sim_identify STATIC identify/identify.cpp)
add_library(twistbench::sim_identify ALIAS twistbench_sim_identify)
target_include_directories(twistbench_sim_identify PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_sim_identify PUBLIC Eigen3::Eigen
                      PRIVATE twistbench::sim_io nlohmann_json::nlohmann_json fmt::fmt
                              twistbench_warnings)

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

# The layers' rule for links, beside the one for includes (tests/tools/layering.py): the
# configuration fails when `target` reaches one of the FORBIDDEN targets through its link
# libraries, directly or not.
function(twistbench_forbid_links target)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue current)
    if(current IN_LIST seen OR NOT TARGET ${current})
      continue()
    endif()
    list(APPEND seen ${current})
    get_target_property(aliased ${current} ALIASED_TARGET)
    if(aliased)
      list(APPEND queue ${aliased})
      continue()
    endif()
    get_target_property(imported ${current} IMPORTED)
    if(imported)
      get_target_property(libs ${current} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(libs ${current} LINK_LIBRARIES)
    endif()
    if(libs)
      list(APPEND queue ${libs})
    endif()
  endwhile()
  foreach(forbidden IN LISTS ARGN)
    if(forbidden IN_LIST seen)
      message(FATAL_ERROR "${target} links ${forbidden}, a library above it (sim/CMakeLists.txt)")
    endif()
  endforeach()
endfunction()

# the scenario's structs link nothing but controller; no backend, and nothing below the loader,
# links the loader or yaml-cpp
twistbench_forbid_links(twistbench_sim_scenario yaml-cpp twistbench_sim_config
                        twistbench_sim_disturbances twistbench_sim_loader twistbench_sim_firmware
                        twistbench_sim_hal twistbench_sim_io)
foreach(lower sim_config sim_disturbances sim_plant sim_firmware sim_hal)
  twistbench_forbid_links(twistbench_${lower} yaml-cpp twistbench_sim_loader twistbench_sim_run)
endforeach()
foreach(name IN LISTS TWISTBENCH_BACKENDS)
  twistbench_forbid_links(twistbench_sim_${name} yaml-cpp twistbench_sim_loader twistbench_sim_run)
endforeach()
