# A project of a twistbench user: finds the installed package, runs a scenario from C++, and
# builds a control law of its own as a plugin (the installed PI example) for the installed CLI.
cmake_minimum_required(VERSION 3.25)
project(twistbench_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(twistbench 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE twistbench::sim_run)
target_compile_definitions(consumer PRIVATE TWISTBENCH_DATA_DIR="${twistbench_DATA_DIR}")
# a law of one's own, built against the installed ABI header alone
twistbench_add_law_plugin(my_pi_law ${twistbench_DATA_DIR}/scenarios/laws/pi_s_plugin.cpp)
