# The fuzz targets (docs/limits.md, "Fuzzing"). With TWISTBENCH_FUZZ (Clang) each is a libFuzzer
# binary, `tools/fuzz.sh` runs them; otherwise each is linked with replay_main.cpp. Either way
# a FuzzReplay_<name> test runs the target once on its seed corpus (the bundled files) and on
# the inputs that once crashed it (regressions/<name>/).
set(fuzz_seed_scenario ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/tests/data
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario)
set(fuzz_seed_study ${PROJECT_SOURCE_DIR}/scenarios/studies ${PROJECT_SOURCE_DIR}/scenarios/ci)
set(fuzz_seed_reference_csv ${PROJECT_SOURCE_DIR}/tests/data)
set(fuzz_seed_journal ${CMAKE_CURRENT_SOURCE_DIR}/corpus/journal)
set(fuzz_seed_arcos ${CMAKE_CURRENT_SOURCE_DIR}/corpus/arcos)
set(fuzz_seed_planner ${CMAKE_CURRENT_SOURCE_DIR}/corpus/planner)
set(fuzz_seed_expression ${CMAKE_CURRENT_SOURCE_DIR}/corpus/expression)
set(fuzz_seed_override ${CMAKE_CURRENT_SOURCE_DIR}/corpus/override)
set(fuzz_seed_plant ${CMAKE_CURRENT_SOURCE_DIR}/corpus/plant ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario)
set(fuzz_lib_scenario sim_loader)
set(fuzz_lib_study sim_study)
set(fuzz_lib_reference_csv sim_loader)
set(fuzz_lib_journal sim_study)
set(fuzz_lib_arcos sim_arcos)
set(fuzz_lib_planner controller)
set(fuzz_lib_plant sim_run)
set(fuzz_lib_expression sim_study)
set(fuzz_lib_override sim_loader)

set(TWISTBENCH_FUZZ_TARGETS scenario study reference_csv journal arcos planner plant expression override)
set(TWISTBENCH_FUZZ_TARGETS ${TWISTBENCH_FUZZ_TARGETS} PARENT_SCOPE)
foreach(name ${TWISTBENCH_FUZZ_TARGETS})
  set(target twistbench_fuzz_${name})
  add_executable(${target} fuzz_${name}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE twistbench::${fuzz_lib_${name}} twistbench_warnings)
  target_compile_definitions(${target} PRIVATE TWISTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(replay_flags)
  if(TWISTBENCH_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(replay_flags -runs=0)
  else()
    target_sources(${target} PRIVATE replay_main.cpp)
  endif()
  # the seed folders and the regression inputs, each run once
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  add_test(NAME FuzzReplay_${name}
           COMMAND ${target} ${replay_flags} ${fuzz_seed_${name}} ${regressions})
endforeach()

# the seed folders of every target, for tools/fuzz.sh
set(lines)
foreach(name ${TWISTBENCH_FUZZ_TARGETS})
  string(REPLACE ";" " " seeds "${fuzz_seed_${name}}")
  string(APPEND lines "${name} ${seeds}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${lines}")
