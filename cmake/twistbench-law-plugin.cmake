# twistbench_add_law_plugin(TARGET SOURCE...): a control law built out of tree, as a plugin that
# twistbench loads at run time (`controller.type: plugin`, docs/plugin_laws.md). The sources
# include "sim/laws/law_plugin.hpp" (the ABI, and nothing else of twistbench) and end with
# TWISTBENCH_LAW_PLUGIN(Class, "name"). The library is TARGET.so, exporting only the ABI's two
# functions. Installed with the package: find_package(twistbench) defines it.
function(twistbench_add_law_plugin target)
  if(NOT ARGN)
    message(FATAL_ERROR "twistbench_add_law_plugin(${target} ...): no sources")
  endif()
  add_library(${target} MODULE ${ARGN})
  set_target_properties(${target} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  target_compile_features(${target} PRIVATE cxx_std_20)
  target_link_libraries(${target} PRIVATE twistbench::law_plugin)
endfunction()
