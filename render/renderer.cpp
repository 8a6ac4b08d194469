#include "render/renderer.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "render/camera.hpp"
#include "render/render_backend.hpp"

namespace twistbench::render {

namespace {

constexpr int kMaxImageSide = 8192;

std::string SceneProblem(const Scene& scene) {
  if (scene.width_px < 1 || scene.height_px < 1 || scene.width_px > kMaxImageSide ||
      scene.height_px > kMaxImageSide) {
    return "render: image size " + std::to_string(scene.width_px) + "x" +
           std::to_string(scene.height_px) + " outside [1, " + std::to_string(kMaxImageSide) + "]";
  }
  if (std::string p = CameraProblem(scene.camera); !p.empty()) return "render: " + p;
  if (scene.antialiasing.samples < 1) return "render: antialiasing.samples must be >= 1";
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    if (scene.robots[i].mesh_path.empty()) {
      return "render: robot " + std::to_string(i) + " has no mesh file";
    }
  }
  return {};
}

// Where the module may be: $TWISTBENCH_RENDER_MODULE alone when it is set; else beside the
// binary that holds this code, in ../LIBDIR/twistbench/ (the build tree's executables and
// tests, and an installed twistbench wherever it was installed), then the configured install
// prefix's (a program of a user's own, linked against the installed library).
std::vector<std::string> ModuleCandidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("TWISTBENCH_RENDER_MODULE"); env != nullptr && *env != '\0')
    return {env};
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&SceneProblem), &info) != 0 && info.dli_fname != nullptr) {
    std::string binary = info.dli_fname;
    const std::size_t slash = binary.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : binary.substr(0, slash);
    out.push_back(dir + "/../" TWISTBENCH_RENDER_MODULE_RELATIVE);
  }
  out.emplace_back(TWISTBENCH_RENDER_MODULE_INSTALLED);
  return out;
}

// The backend from the first candidate that loads, or why none did. The module stays loaded
// for the rest of the process: LLVM's and Mesa's threads and exit handlers point into it.
std::pair<std::unique_ptr<RenderBackend>, std::string> LoadBackend() {
  std::string tried;
  for (const std::string& path : ModuleCandidates()) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      tried += "\n  " + path + ": " + (why != nullptr ? why : "cannot load it");
      continue;
    }
    auto make = reinterpret_cast<MakeRenderBackendFn>(dlsym(handle, kMakeRenderBackend));
    if (make == nullptr) {
      tried += "\n  " + path + ": has no " + kMakeRenderBackend;
      continue;
    }
    return {std::unique_ptr<RenderBackend>(make()), std::string()};
  }
  return {nullptr,
          "render: cannot load the OSMesa renderer (set TWISTBENCH_RENDER_MODULE to "
          "libtwistbench_render_osmesa.so); tried:" +
              tried};
}

}  // namespace

struct Renderer::Context {
  std::unique_ptr<RenderBackend> backend;
  std::string error;  // why there is no backend
};

Renderer::Renderer() = default;

Renderer::~Renderer() = default;

std::string Renderer::gl_description() const {
  return context_ && context_->backend ? context_->backend->description() : "";
}

RenderResult Renderer::Render(const Scene& scene) {
  RenderResult result;
  if (std::string p = SceneProblem(scene); !p.empty()) {
    result.error = p;
    return result;
  }
  // every robot's mesh, before any GL work
  std::vector<std::shared_ptr<const Mesh>> meshes;
  for (const RobotInstance& r : scene.robots) {
    MeshLoadResult m = meshes_.Get(r.mesh_path);
    if (!m.ok()) {
      result.error = "render: " + m.error;
      return result;
    }
    meshes.push_back(std::move(m.mesh));
  }
  // the module, loaded once
  if (!context_) {
    context_ = std::make_unique<Context>();
    std::tie(context_->backend, context_->error) = LoadBackend();
  }
  if (!context_->backend) {
    result.error = context_->error;
    return result;
  }
  return context_->backend->Draw(scene, meshes);
}

RenderResult Renderer::RenderToPng(const Scene& scene, const std::filesystem::path& png_path,
                                   const PngOptions& options) {
  RenderResult r = Render(scene);
  if (!r.ok()) return r;
  if (std::string e = WritePng(r.image, png_path, options); !e.empty()) r.error = e;
  return r;
}

}  // namespace twistbench::render
