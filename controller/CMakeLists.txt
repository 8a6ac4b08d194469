# controller/: pure computation, Eigen only (no I/O, no YAML, no Bullet).

# the control laws: one file each in laws/, named as the law (smc_bl.cpp is controller.type:
# smc_bl and defines SmcBlLaw()); their table (ControlLaws()) and controller.type's documented
# choices (ControlLawChoices(), declared in law_names.hpp) are generated from the file names, so a
# new law is its file, and only the table recompiles for it
file(GLOB TWISTBENCH_LAW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/laws/*.cpp)
list(SORT TWISTBENCH_LAW_SOURCES)
set(TWISTBENCH_LAW_DECLS "")
set(TWISTBENCH_LAW_LIST "")
set(TWISTBENCH_LAW_CHOICES "")
foreach(source IN LISTS TWISTBENCH_LAW_SOURCES)
  get_filename_component(law ${source} NAME_WE)
  twistbench_entry_name(${law} "${source} (a control law)" camel)
  string(APPEND TWISTBENCH_LAW_DECLS "const ControlLawInfo& ${camel}Law();  // ${law}.cpp\n")
  string(APPEND TWISTBENCH_LAW_LIST "      ${camel}Law(),\n")
  if(TWISTBENCH_LAW_CHOICES)
    string(APPEND TWISTBENCH_LAW_CHOICES " | ")
  endif()
  string(APPEND TWISTBENCH_LAW_CHOICES "`${law}`")
endforeach()
# and the laws from outside: a class in a Python file, a plugin built out of tree (sim/laws/)
string(APPEND TWISTBENCH_LAW_CHOICES " | `python` | `plugin`")
twistbench_generate_table(controller/law_names.hpp.in controller/control_laws.cpp.in)

add_library(twistbench_controller STATIC
  error_model.cpp
  tracking_controller.cpp
  control_law.cpp
  ${TWISTBENCH_LAW_SOURCES}
  ${TWISTBENCH_GENERATED_INCLUDE}/control_laws.cpp
  metrics.cpp
  odometry.cpp
  excitation.cpp
  path_family.cpp
  velocity_profile.cpp
  waypoint_planner.cpp
  table_reference.cpp
)
add_library(twistbench::controller ALIAS twistbench_controller)
target_include_directories(twistbench_controller PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<BUILD_INTERFACE:${TWISTBENCH_GENERATED_INCLUDE}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_controller PUBLIC Eigen3::Eigen PRIVATE twistbench_warnings)
