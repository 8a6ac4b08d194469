find_package(GTest REQUIRED)
include(GoogleTest)

# tests mirror the libraries: tests/<lib>/<file>_test.cpp
add_executable(twistbench_controller_tests
  controller/error_model_test.cpp
  controller/tracking_controller_test.cpp
  controller/metrics_test.cpp
  controller/odometry_test.cpp
  controller/velocity_profile_test.cpp
  controller/waypoint_planner_test.cpp
  controller/table_reference_test.cpp
)
target_include_directories(twistbench_controller_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twistbench_controller_tests PRIVATE twistbench::controller GTest::gtest_main
                      twistbench_warnings)
gtest_discover_tests(twistbench_controller_tests DISCOVERY_TIMEOUT 60)

add_executable(twistbench_sim_tests
  sim/scenario_loader_test.cpp
  sim/disturbance_loader_test.cpp
  sim/disturbance_kind_test.cpp
  sim/kinematic_robot_test.cpp
  sim/firmware_robot_test.cpp
  sim/golden_test.cpp
  sim/io_test.cpp
  sim/validation_test.cpp
  sim/runner_test.cpp
  sim/bullet_robot_test.cpp
  sim/disturbance_test.cpp
  sim/drive_train_test.cpp
)
target_include_directories(twistbench_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twistbench_sim_tests PRIVATE twistbench::sim_run twistbench::sim_bullet fmt::fmt GTest::gtest_main
                      twistbench_warnings)
target_compile_definitions(twistbench_sim_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(twistbench_sim_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# studies, and compare's reports for CI systems (JUnit XML and markdown from a report made by
# hand, the files written and the paths refused)
add_executable(twistbench_study_tests study/batch_test.cpp study/study_test.cpp study/compare_test.cpp)
target_link_libraries(twistbench_study_tests PRIVATE twistbench::sim_study GTest::gtest_main
                      twistbench_warnings)
target_compile_definitions(twistbench_study_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(twistbench_study_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# the project's own CI comparison of STSMC against SMC: fails when a check of the suite fails
add_test(NAME CompareCiSuite
         COMMAND twistbench compare ${PROJECT_SOURCE_DIR}/scenarios/ci/suite.yaml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/compare_ci)

# the CLI, run as a user runs it: exit codes, messages, files
add_executable(twistbench_cli_tests tools/cli_test.cpp)
target_include_directories(twistbench_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(twistbench_cli_tests PRIVATE twistbench::render twistbench::sim_arcos GTest::gtest_main
                      twistbench_warnings)
target_compile_definitions(twistbench_cli_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TWISTBENCH_CLI="$<TARGET_FILE:twistbench>")
add_dependencies(twistbench_cli_tests twistbench)
gtest_discover_tests(twistbench_cli_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# the renderer: meshes, cameras, PNG files, off-screen pictures checked pixel by pixel, and the
# plot script run as the CLI runs it
add_executable(twistbench_render_tests
  render/camera_test.cpp
  render/polygon_test.cpp
  render/mesh_test.cpp
  render/image_test.cpp
  render/renderer_test.cpp
  render/plot_run_test.cpp
)
target_include_directories(twistbench_render_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(twistbench_render_tests PRIVATE twistbench::render GTest::gtest_main
                      twistbench_warnings)
target_compile_definitions(twistbench_render_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(twistbench_render_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# sim/outputs: the `snapshots:` key, the snapshot scene builder and log.csv read back
add_executable(twistbench_outputs_tests outputs/snapshots_test.cpp)
target_include_directories(twistbench_outputs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twistbench_outputs_tests PRIVATE twistbench::sim_outputs
                      fmt::fmt GTest::gtest_main twistbench_warnings)
target_compile_definitions(twistbench_outputs_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(twistbench_outputs_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# sharded studies on real engines: a private single-node Slurm cluster (munged, slurmctld,
# slurmd) runs cluster_smoke.yaml as a job array, GNU parallel runs it in shards, and both merges
# must equal the unsharded run byte for byte (docs/cluster.md). Exit 77: the machine cannot run
# the daemons (not root, no packages), printed by the script.
add_test(NAME SlurmShardsMergeEqualUnsharded
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/slurm/test_slurm.sh $<TARGET_FILE:twistbench>)
set_tests_properties(SlurmShardsMergeEqualUnsharded PROPERTIES
                     TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS cluster)

# ARCOS: packets against hand-worked bytes, the receiver under noise, the robot side over real
# loopback sockets (scripted client, fuzzing), the arcos backend against the server
add_executable(twistbench_arcos_tests
  arcos/packet_test.cpp
  arcos/firmware_test.cpp
  arcos/arcos_server_test.cpp
  arcos/arcos_scenario_test.cpp
  arcos/arcos_robot_test.cpp
)
target_include_directories(twistbench_arcos_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twistbench_arcos_tests PRIVATE twistbench::sim_arcos twistbench::sim_run util
                      GTest::gtest_main twistbench_warnings)
target_compile_definitions(twistbench_arcos_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TWISTBENCH_CLI="$<TARGET_FILE:twistbench>")
add_dependencies(twistbench_arcos_tests twistbench)
gtest_discover_tests(twistbench_arcos_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# the installed package as a user's project finds it (find_package(twistbench)); runs after the
# build, installing into a folder of its own
add_test(NAME ConsumerProjectFindsTheInstalledPackage
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(ConsumerProjectFindsTheInstalledPackage PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# docs/metrics.md's tables are generated from the code's tables: fails when they are stale
add_test(NAME GeneratedDocsAreCurrent
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/generate_docs.py $<TARGET_FILE:twistbench> --check)

# fuzz targets, replayed on their seeds and regression inputs
add_subdirectory(fuzz)

# `compare --junit --markdown` read as CI systems read them: xml.etree parses the XML of a
# passing, a failing and a lost suite (tests/data/compare, about a second in all) and checks its
# counts against compare's verdict and exit code (docs/ci.md)
add_test(NAME CompareJunitXmlCountsMatchTheVerdict
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/compare_junit_test.py
                 $<TARGET_FILE:twistbench> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/compare_junit)
set_tests_properties(CompareJunitXmlCountsMatchTheVerdict PROPERTIES TIMEOUT 120)
