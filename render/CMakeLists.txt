# render/: the OSMesa off-screen renderer. Plain scene data in (poses, polylines, regions, mesh
# paths), images and PNG files out; no Bullet or sim types. OpenGL comes from libOSMesa alone
# (never libGL or GLU, whose dispatcher has no context off-screen).
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(twistbench_render STATIC
  camera.cpp
  image.cpp
  mesh.cpp
  polygon.cpp
  renderer.cpp
  scene.cpp
)
add_library(twistbench::render ALIAS twistbench_render)
target_include_directories(twistbench_render PUBLIC $<BUILD_INTERFACE:${TWISTBENCH_INCLUDE_ROOT}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twistbench>)
target_link_libraries(twistbench_render PUBLIC Eigen3::Eigen
                      PRIVATE twistbench::sim_io assimp::assimp PNG::PNG ${CMAKE_DL_LIBS}
                              twistbench_warnings)
# the module links it into a shared object
set_property(TARGET twistbench_render twistbench_sim_io PROPERTY POSITION_INDEPENDENT_CODE ON)

# The GL half, the one part that links libOSMesa (and through it LLVM, 20-30 ms of loading):
# a module that Renderer loads on its first Render (renderer.cpp, render_backend.hpp), so that
# a process that renders nothing never loads it. It sits in LIBDIR/twistbench/ of the build
# tree and of the install, where Renderer looks for it beside the binary that holds it.
set(TWISTBENCH_RENDER_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/twistbench)
add_library(twistbench_render_osmesa MODULE osmesa_backend.cpp)
set_target_properties(twistbench_render_osmesa PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${TWISTBENCH_RENDER_MODULE_DIR})
target_link_libraries(twistbench_render_osmesa PRIVATE twistbench_render PkgConfig::OSMESA
                      twistbench_warnings)
target_compile_definitions(twistbench_render PRIVATE
  TWISTBENCH_RENDER_MODULE_RELATIVE="${TWISTBENCH_RENDER_MODULE_DIR}/$<TARGET_FILE_NAME:twistbench_render_osmesa>"
  TWISTBENCH_RENDER_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/twistbench/$<TARGET_FILE_NAME:twistbench_render_osmesa>")
install(TARGETS twistbench_render_osmesa LIBRARY DESTINATION ${TWISTBENCH_RENDER_MODULE_DIR})
