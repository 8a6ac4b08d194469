# `import twistbench`: the library (load, run, batch, compare) as a Python module, built with
# pybind11 for Debian's /usr/bin/python3 (docs/python.md). The module lands in
# ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/python) and `cmake --install` puts it in
# ${TWISTBENCH_PYTHON_INSTALL_DIR} under the prefix.

# Debian's interpreter, not whatever `python3` is first on PATH (a pyenv one has no numpy,
# pybind11 or pandas from Debian)
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "TWISTBENCH_BUILD_PYTHON needs Python 3 headers and pybind11 (Debian: "
          "apt-get install python3-dev pybind11-dev python3-pybind11; tools/setup.sh installs "
          "them), or configure with -DTWISTBENCH_BUILD_PYTHON=OFF")
endif()

# the static libraries end up in a shared object: position-independent code
get_property(backends GLOBAL PROPERTY TWISTBENCH_BACKENDS)  # sim/'s backend folders
list(TRANSFORM backends PREPEND sim_)
foreach(lib controller sim_io sim_hal sim_firmware sim_scenario sim_config sim_disturbances
            sim_loader sim_plant sim_laws ${backends}
            sim_run sim_study sim_identify sim_report)
  set_property(TARGET twistbench_${lib} PROPERTY POSITION_INDEPENDENT_CODE ON)
endforeach()

pybind11_add_module(twistbench_python MODULE NO_EXTRAS twistbench_module.cpp)
set_target_properties(twistbench_python PROPERTIES
  OUTPUT_NAME twistbench
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(twistbench_python PRIVATE twistbench::sim_study twistbench::sim_run twistbench::sim_identify
                      twistbench::sim_report twistbench::sim_io fmt::fmt twistbench_warnings)

set(TWISTBENCH_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the module, relative to the prefix")
install(TARGETS twistbench_python LIBRARY DESTINATION ${TWISTBENCH_PYTHON_INSTALL_DIR})

# the pytest suite (tests/python), run by ctest with the interpreter the module is built for
if(TWISTBENCH_BUILD_TESTS)
  add_test(NAME PythonModuleTests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(PythonModuleTests PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TWISTBENCH_CLI=$<TARGET_FILE:twistbench>;TWISTBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};TWISTBENCH_BUILD_DIR=${CMAKE_BINARY_DIR}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # docs/paper_claims.md is what tools/paper_claims.py measures (about 50 s on 2 cores): fails
  # when a number or a verdict of the paper's claims changes
  add_test(NAME PaperClaimsAreCurrent
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/paper_claims.py --check --jobs 2)
  set_tests_properties(PaperClaimsAreCurrent PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # the identification section of docs/validation.md and the lag section of docs/identify.md
  # are what tools/identification.py measures (about 10 s on 2 cores)
  add_test(NAME IdentificationIsCurrent
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/identification.py --check --jobs 2)
  set_tests_properties(IdentificationIsCurrent PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # the cross-engine section of docs/validation.md is what tools/cross_engine.py measures (about
  # 50 s on 2 cores): fails when Bullet or MuJoCo, or their agreement, changes
  add_test(NAME CrossEngineIsCurrent
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/cross_engine.py --check --jobs 2)
  set_tests_properties(CrossEngineIsCurrent PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # docs/results.md's generated blocks are what tools/results.py measures and the tables it
  # copies from the pages above: fails when a figure of the results page changes. All but the
  # engines study (about 80 s on 2 cores); that one (90 s more) .ci/run checks after the suite,
  # to keep the suite near 10 minutes
  add_test(NAME ResultsAreCurrent
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/results.py --check --jobs 2
                   --skip engines)
  set_tests_properties(ResultsAreCurrent PROPERTIES
    TIMEOUT 900
    PROCESSORS 2
    COST 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
