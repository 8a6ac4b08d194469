# the `twistbench` command line
add_executable(twistbench twistbench_main.cpp study_commands.cpp serve_command.cpp
               identify_command.cpp)
target_link_libraries(twistbench PRIVATE twistbench::sim_run twistbench::sim_study twistbench::sim_identify
                      twistbench::sim_outputs twistbench::sim_report twistbench::render CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      twistbench_warnings)
# the renderer's OSMesa module, which it loads on its first snapshot
add_dependencies(twistbench twistbench_render_osmesa)
target_compile_definitions(twistbench PRIVATE TWISTBENCH_VERSION="${PROJECT_VERSION}"
                           TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TWISTBENCH_BUILD_BENCHMARKS)
  target_sources(twistbench PRIVATE bench.cpp bullet_choice_bench.cpp render_bench.cpp)
  target_link_libraries(twistbench PRIVATE benchmark::benchmark PkgConfig::BULLET twistbench::render)
  target_compile_definitions(twistbench PRIVATE TWISTBENCH_HAVE_BENCHMARK=1)
endif()

install(TARGETS twistbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# the bundled plugin law (scenarios/laws/pi_s_plugin.cpp), which scenarios name `pi_s_plugin`
twistbench_add_law_plugin(pi_s_plugin ${PROJECT_SOURCE_DIR}/scenarios/laws/pi_s_plugin.cpp)
target_link_libraries(pi_s_plugin PRIVATE twistbench_warnings)
set_target_properties(pi_s_plugin PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${TWISTBENCH_LAW_PLUGIN_DIR})
add_dependencies(twistbench pi_s_plugin)
install(TARGETS pi_s_plugin LIBRARY DESTINATION ${TWISTBENCH_LAW_PLUGIN_DIR})
# the plot scripts, where the binary looks for them: share/twistbench/tools beside its folder,
# in the build tree as once installed
foreach(script plot_run.py plot_study.py plot_tune.py plot_identify.py)
  configure_file(${script} ${CMAKE_BINARY_DIR}/share/twistbench/tools/${script} COPYONLY)
  install(PROGRAMS ${script} DESTINATION ${CMAKE_INSTALL_DATADIR}/twistbench/tools)
endforeach()
