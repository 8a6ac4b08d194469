# the `twistbench` command line
add_executable(twistbench twistbench_main.cpp study_commands.cpp serve_command.cpp snapshots.cpp
               plots.cpp)
target_link_libraries(twistbench PRIVATE twistbench::sim_run twistbench::sim_study
                      twistbench::render CLI11::CLI11 fmt::fmt twistbench_warnings)
target_compile_definitions(twistbench PRIVATE TWISTBENCH_VERSION="${PROJECT_VERSION}"
                           TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TWISTBENCH_BUILD_BENCHMARKS)
  target_sources(twistbench PRIVATE bench.cpp bullet_choice_bench.cpp render_bench.cpp)
  target_link_libraries(twistbench PRIVATE benchmark::benchmark PkgConfig::BULLET twistbench::render)
  target_compile_definitions(twistbench PRIVATE TWISTBENCH_HAVE_BENCHMARK=1)
endif()
