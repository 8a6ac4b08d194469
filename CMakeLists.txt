cmake_minimum_required(VERSION 3.25)
project(twistbench VERSION 0.1.0 LANGUAGES CXX)

option(TWISTBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TWISTBENCH_BUILD_BENCHMARKS "Build Google Benchmark cases into `twistbench bench`" ON)
option(TWISTBENCH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(TWISTBENCH_FUZZ "Build the fuzz targets as libFuzzer binaries (Clang; tools/fuzz.sh)" OFF)
option(TWISTBENCH_BUILD_PYTHON
       "Build `import twistbench` with pybind11 for /usr/bin/python3 (not with the sanitizers)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# Boost.Math's normal distribution for the bootstrap's BCa intervals (header-only)
find_package(Boost 1.74 REQUIRED)
# Bullet in double precision: the pkg-config module carries -DBT_USE_DOUBLE_PRECISION, so every
# target that sees a Bullet header gets the same definition (linked PRIVATE, sim/bullet only)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# NLopt's C++ build (Debian libnlopt-cxx-dev): `twistbench tune`'s optimisers
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
# MuJoCo 2.2 (Debian libmujoco-dev): the second physics engine, `robot.backend: mujoco`
# (its CMake target names /usr/include/libqhull_r, which libqhull-dev provides)
find_package(mujoco 2.2 REQUIRED)
if(TWISTBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# warnings for our own targets only
add_library(twistbench_warnings INTERFACE)
target_compile_options(twistbench_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
# CI's test build treats a warning as an error (tools/test.sh sets it)
option(TWISTBENCH_WERROR "Warnings are errors" OFF)
if(TWISTBENCH_WERROR)
  target_compile_options(twistbench_warnings INTERFACE -Werror)
endif()
if(TWISTBENCH_SANITIZE)
  target_compile_options(twistbench_warnings INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer)
  target_link_options(twistbench_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(TWISTBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TWISTBENCH_FUZZ needs Clang (libFuzzer): CXX=clang++-14")
  endif()
  # coverage for libFuzzer in every target of ours; the fuzz binaries add its main
  target_compile_options(twistbench_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

# the folder a source tree's includes are relative to ("controller/types.hpp")
set(TWISTBENCH_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
include(GNUInstallDirs)

# The C++ name of an entry of a generated table (control laws, disturbance types, backends) from
# its file's or folder's name, gyro_scale -> GyroScale; a name not in snake_case stops the
# configure, naming `what`
function(twistbench_entry_name name what out)
  if(NOT name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "${what}: its name, ${name}, is not in snake_case")
  endif()
  string(REPLACE "_" ";" words ${name})
  set(camel "")
  foreach(word IN LISTS words)
    string(SUBSTRING ${word} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${word} 1 -1 rest)
    string(APPEND camel ${first}${rest})
  endforeach()
  set(${out} ${camel} PARENT_SCOPE)
endfunction()

# A generated table from its templates (source-root relative, ending in .in, filled with the
# caller's variables): the header into the build's generated include folder (and the install,
# at the same path), the source beside it.
set(TWISTBENCH_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated)
function(twistbench_generate_table header_in source_in)
  string(REGEX REPLACE "\\.in$" "" header ${header_in})
  string(REGEX REPLACE "\\.in$" "" source ${source_in})
  get_filename_component(source ${source} NAME)
  get_filename_component(folder ${header} DIRECTORY)
  configure_file(${PROJECT_SOURCE_DIR}/${header_in} ${TWISTBENCH_GENERATED_INCLUDE}/${header} @ONLY)
  configure_file(${PROJECT_SOURCE_DIR}/${source_in} ${TWISTBENCH_GENERATED_INCLUDE}/${source} @ONLY)
  install(FILES ${TWISTBENCH_GENERATED_INCLUDE}/${header}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twistbench/${folder})
endfunction()

# control laws built as plugins (twistbench_add_law_plugin), and where they go: the same folder
# in the build tree as once installed, where a plugin named without a / is looked for
include(cmake/twistbench-law-plugin.cmake)
set(TWISTBENCH_LAW_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/twistbench/laws)
add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(tools)

# the installable package: libraries, headers, the CLI, models, scenarios, plot scripts and
# twistbench-config.cmake, so that find_package(twistbench) gives twistbench::sim_run and the rest
get_property(TWISTBENCH_BACKENDS GLOBAL PROPERTY TWISTBENCH_BACKENDS)  # sim/'s backend folders
list(TRANSFORM TWISTBENCH_BACKENDS PREPEND sim_ OUTPUT_VARIABLE TWISTBENCH_BACKEND_LIBRARIES)
set(TWISTBENCH_LIBRARIES controller sim_io sim_hal sim_firmware sim_scenario sim_config
    sim_disturbances sim_loader sim_plant sim_laws
    ${TWISTBENCH_BACKEND_LIBRARIES} sim_run sim_study sim_identify sim_outputs sim_report render
    law_plugin)
foreach(lib ${TWISTBENCH_LIBRARIES})
  set_target_properties(twistbench_${lib} PROPERTIES EXPORT_NAME ${lib})
  list(APPEND TWISTBENCH_LIBRARY_TARGETS twistbench_${lib})
endforeach()
install(TARGETS ${TWISTBENCH_LIBRARY_TARGETS} twistbench_warnings EXPORT twistbench-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY controller sim render DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twistbench
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT twistbench-targets NAMESPACE twistbench::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/twistbench)
include(CMakePackageConfigHelpers)
set(TWISTBENCH_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/twistbench)
configure_package_config_file(cmake/twistbench-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/twistbench-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/twistbench
  PATH_VARS TWISTBENCH_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/twistbench-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/twistbench-config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/twistbench-config-version.cmake
              cmake/twistbench-law-plugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/twistbench)
install(DIRECTORY models scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/twistbench)

if(TWISTBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# the Python module (python/, docs/python.md); after the tests so that it registers its own
if(TWISTBENCH_BUILD_PYTHON AND NOT TWISTBENCH_SANITIZE AND NOT TWISTBENCH_FUZZ)
  add_subdirectory(python)
endif()
