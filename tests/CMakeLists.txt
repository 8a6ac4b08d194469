find_package(GTest REQUIRED)
include(GoogleTest)

# tests mirror the libraries: tests/<lib>/<file>_test.cpp
add_executable(twistbench_controller_tests
  controller/error_model_test.cpp
  controller/tracking_controller_test.cpp
  controller/metrics_test.cpp
  controller/odometry_test.cpp
  controller/path_family_test.cpp
  controller/velocity_profile_test.cpp
  controller/waypoint_planner_test.cpp
  controller/table_reference_test.cpp
  controller/excitation_test.cpp
)
target_include_directories(twistbench_controller_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twistbench_controller_tests PRIVATE twistbench::controller GTest::gtest_main
                      twistbench_warnings)
target_compile_definitions(twistbench_controller_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(twistbench_controller_tests DISCOVERY_TIMEOUT 60)

add_executable(twistbench_sim_tests
  sim/scenario_loader_test.cpp
  sim/disturbance_loader_test.cpp
  sim/disturbance_kind_test.cpp
  sim/kinematic_robot_test.cpp
  sim/firmware_robot_test.cpp
  sim/golden_test.cpp
  sim/loader_messages_test.cpp
  sim/io_test.cpp
  sim/validation_test.cpp
  sim/runner_test.cpp
  sim/engine_robot_test.cpp
  sim/mujoco_scenarios_test.cpp
  sim/physics_accuracy_test.cpp
  sim/disturbance_test.cpp
  sim/drive_train_test.cpp
  sim/dynamic_robot_test.cpp
  sim/identify_test.cpp
  sim/python_law_test.cpp
  sim/plugin_law_test.cpp
)
target_include_directories(twistbench_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the plugin laws' tests load the bundled plugin and these: a law that fails on demand, one of
# another ABI, and a library that is no law
foreach(plugin faulty_law old_abi_law not_a_law)
  twistbench_add_law_plugin(test_${plugin} plugins/${plugin}.cpp)
  target_link_libraries(test_${plugin} PRIVATE twistbench_warnings)
  set_target_properties(test_${plugin} PROPERTIES OUTPUT_NAME ${plugin}
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  add_dependencies(twistbench_sim_tests test_${plugin})
endforeach()
add_dependencies(twistbench_sim_tests pi_s_plugin)
target_compile_definitions(twistbench_sim_tests PRIVATE
  TWISTBENCH_TEST_PLUGINS="${CMAKE_CURRENT_BINARY_DIR}/plugins")
target_link_libraries(twistbench_sim_tests PRIVATE twistbench::sim_run twistbench::sim_bullet twistbench::sim_mujoco twistbench::sim_dynamic twistbench::sim_identify fmt::fmt GTest::gtest_main
                      twistbench_warnings)
target_compile_definitions(twistbench_sim_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(twistbench_sim_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# studies, compare's reports for CI systems (JUnit XML and markdown from a report made by
# hand, the files written and the paths refused), and tune
add_executable(twistbench_study_tests study/batch_test.cpp study/study_test.cpp study/compare_test.cpp
               study/paired_stats_test.cpp study/tune_test.cpp study/expression_test.cpp
               study/pool_test.cpp)
target_link_libraries(twistbench_study_tests PRIVATE twistbench::sim_study GTest::gtest_main
                      nlohmann_json::nlohmann_json
                      twistbench_warnings)
target_include_directories(twistbench_study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(twistbench_study_tests pi_s_plugin)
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
add_dependencies(twistbench_render_tests twistbench_render_osmesa)
target_link_libraries(twistbench_render_tests PRIVATE twistbench::render GTest::gtest_main
                      twistbench_warnings)
target_compile_definitions(twistbench_render_tests PRIVATE
  TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(twistbench_render_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# sim/outputs: the `snapshots:` key, the snapshot scene builder and log.csv read back; the
# report's page from folders the tests write
add_executable(twistbench_outputs_tests outputs/snapshots_test.cpp outputs/report_test.cpp)
target_include_directories(twistbench_outputs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twistbench_outputs_tests PRIVATE twistbench::sim_outputs twistbench::sim_report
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
target_link_libraries(twistbench_arcos_tests PRIVATE twistbench::sim_arcos twistbench::sim_run twistbench::sim_identify util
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

# The README's tasks, their commands run as written (tests/tools/readme_tasks.py): the
# comparison and the study from the built tree; "add your own controller" in a copy of the
# checkout, which it builds (unoptimised, about 2 minutes on both cores) before adding the law
foreach(task compare study own python plugin)
  add_test(NAME ReadmeTask_${task}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/readme_tasks.py ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/readme_${task} ${task})
endforeach()
# the longest test: first, on both cores (it builds with -j2)
set_tests_properties(ReadmeTask_own PROPERTIES TIMEOUT 1800 PROCESSORS 2 COST 1000)
set_tests_properties(ReadmeTask_study PROPERTIES PROCESSORS 2)

# every link of README.md and docs/ resolves inside the repository, anchors included, and no page
# or comment cites an issue number or a path outside the checkout
add_test(NAME DocsLinksResolve
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/docs_links.py ${PROJECT_SOURCE_DIR})

# every library folder includes only its own headers and those of the layers below it
add_test(NAME IncludesPointDownTheLayers
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/layering.py ${PROJECT_SOURCE_DIR})

# the tree's C++ is clang-formatted (.clang-format; tools/format.sh rewrites it)
add_test(NAME SourcesAreClangFormatted COMMAND ${PROJECT_SOURCE_DIR}/tools/format.sh --check)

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

# `twistbench report` pages opened in headless Chromium (tests/tools/report_browser_check.py):
# every image shown, no console error, not blank, no sideways scrolling on a phone; skipped
# (exit 77) only where no Chromium is installed. The run: the push scenario cut to 40 s with
# three snapshots; the study: the bundled wheel-radius study (15 Bullet runs); the comparison:
# CompareCiSuite's folder. The checker's own test: a broken page must fail it.
set(TWISTBENCH_REPORT_WORK ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
add_test(NAME ReportWorkFolderIsEmptied COMMAND ${CMAKE_COMMAND} -E rm -rf ${TWISTBENCH_REPORT_WORK})
set_tests_properties(ReportWorkFolderIsEmptied PROPERTIES FIXTURES_SETUP report_work)
add_test(NAME ReportRunFolder
         COMMAND twistbench run ${PROJECT_SOURCE_DIR}/scenarios/disturbances/push.yaml
                 --set duration_s=40 --set snapshots.every_s=20 --set snapshots.size_px[0]=640
                 --set snapshots.size_px[1]=360 --out ${TWISTBENCH_REPORT_WORK}/run)
add_test(NAME ReportStudyFolder
         COMMAND twistbench batch ${PROJECT_SOURCE_DIR}/scenarios/studies/wheel_radius.yaml
                 --out ${TWISTBENCH_REPORT_WORK}/wheel_radius -q)
set_tests_properties(ReportRunFolder PROPERTIES FIXTURES_SETUP report_run
                     FIXTURES_REQUIRED report_work)
set_tests_properties(ReportStudyFolder PROPERTIES FIXTURES_SETUP report_study
                     FIXTURES_REQUIRED report_work TIMEOUT 300)
set_tests_properties(CompareCiSuite PROPERTIES FIXTURES_SETUP compare_ci_folder)
foreach(page run:report_run:10 wheel_radius:report_study:6)
  string(REPLACE ":" ";" parts ${page})
  list(GET parts 0 folder)
  list(GET parts 1 fixture)
  list(GET parts 2 min_images)
  add_test(NAME ReportOpensInChromium_${folder}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/report_browser_check.py
                   ${TWISTBENCH_REPORT_WORK}/${folder}/report.html --min-images ${min_images}
                   --screenshot ${TWISTBENCH_REPORT_WORK}/${folder}.png)
  set_tests_properties(ReportOpensInChromium_${folder} PROPERTIES FIXTURES_REQUIRED ${fixture}
                       SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
add_test(NAME ReportOpensInChromium_compare
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/report_browser_check.py
                 ${CMAKE_CURRENT_BINARY_DIR}/compare_ci/report.html
                 --screenshot ${TWISTBENCH_REPORT_WORK}/compare.png)
set_tests_properties(ReportOpensInChromium_compare PROPERTIES
                     FIXTURES_REQUIRED "compare_ci_folder;report_work"
                     SKIP_RETURN_CODE 77 TIMEOUT 120)
add_test(NAME ReportBrowserCheckFailsABrokenPage
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/report_browser_check.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/report/broken_page.html --expect-failure
                 --screenshot ${TWISTBENCH_REPORT_WORK}/broken.png)
set_tests_properties(ReportBrowserCheckFailsABrokenPage PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
                     FIXTURES_REQUIRED report_work)
