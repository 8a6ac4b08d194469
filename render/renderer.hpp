#pragma once
/// The off-screen renderer: an OSMesa (software OpenGL, no X, no GPU) context that turns a
/// Scene into an Image and, if asked, a PNG file.

#include <filesystem>
#include <memory>
#include <string>

#include "render/image.hpp"
#include "render/mesh.hpp"
#include "render/scene.hpp"

namespace twistbench::render {

/// An image or why there is none.
struct RenderResult {
  Image image;        ///< the picture, top row first (empty on error)
  std::string error;  ///< empty on success; else e.g. "mesh FILE: assimp cannot read it: ..."
  std::string antialiasing;  ///< what smoothed the edges: "msaa 4x", "supersample 2x", "none"
  bool ok() const { return error.empty(); }
};

/// Renders scenes off-screen. Owns one OSMesa context (made on the first Render) and a mesh
/// cache; the context is made current on the calling thread for each call, so one Renderer
/// must not be used by two threads at once (use one Renderer per thread). Non-copyable.
class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene`. Bad input (an image size outside [1, 8192], a bad camera, a robot without
  /// a mesh file, a mesh that cannot be read) gives an error, never a crash.
  RenderResult Render(const Scene& scene);

  /// Draws `scene` and writes it to `png_path` atomically (WritePng). The image is returned
  /// as well.
  RenderResult RenderToPng(const Scene& scene, const std::filesystem::path& png_path,
                           const PngOptions& options = {});

  /// The meshes this renderer has loaded.
  MeshCache& mesh_cache() { return meshes_; }

  /// "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Compatibility Profile) Mesa 22.3.6" once
  /// a context exists, else empty.
  std::string gl_description() const;

 private:
  struct Context;
  MeshCache meshes_;
  std::unique_ptr<Context> context_;
};

}  // namespace twistbench::render
