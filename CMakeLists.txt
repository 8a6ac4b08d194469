cmake_minimum_required(VERSION 3.25)
project(twistbench VERSION 0.1.0 LANGUAGES CXX)

option(TWISTBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TWISTBENCH_BUILD_BENCHMARKS "Build Google Benchmark cases into `twistbench bench`" ON)
option(TWISTBENCH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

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
# Bullet in double precision: the pkg-config module carries -DBT_USE_DOUBLE_PRECISION, so every
# target that sees a Bullet header gets the same definition (linked PRIVATE, sim/bullet only)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
if(TWISTBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# warnings for our own targets only
add_library(twistbench_warnings INTERFACE)
target_compile_options(twistbench_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
if(TWISTBENCH_SANITIZE)
  target_compile_options(twistbench_warnings INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer)
  target_link_options(twistbench_warnings INTERFACE -fsanitize=address,undefined)
endif()

# the folder a source tree's includes are relative to ("controller/types.hpp")
set(TWISTBENCH_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(tools)

if(TWISTBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
