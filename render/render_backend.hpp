#pragma once
/// What the OSMesa module gives Renderer (render/renderer.hpp): the GL half of drawing a scene.
/// Renderer checks the scene and loads its meshes; the backend, built as a module of its own
/// (libtwistbench_render_osmesa.so, render/osmesa_backend.cpp), makes the GL context and draws.
/// Renderer loads the module on its first Render, so that a process that renders nothing never
/// loads libOSMesa and LLVM behind it.

#include <memory>
#include <string>
#include <vector>

#include "render/mesh.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"

namespace twistbench::render {

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;
  /// Draws `scene`, which Renderer has checked, with the meshes of its robots in order.
  virtual RenderResult Draw(const Scene& scene,
                            const std::vector<std::shared_ptr<const Mesh>>& meshes) = 0;
  /// The GL's renderer and version once a context exists, else empty.
  virtual std::string description() const = 0;
};

/// The module's entry point, `extern "C"`: a new backend that the caller owns.
inline constexpr const char* kMakeRenderBackend = "twistbench_make_osmesa_backend";
using MakeRenderBackendFn = RenderBackend* (*)();

}  // namespace twistbench::render
