#pragma once
/// Meshes read with assimp into plain triangle arrays, grouped by node and material, and a
/// cache that loads each file once.

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "render/types.hpp"

namespace twistbench::render {

/// The triangles of one material under one top-level node, in the mesh file's frame (for a
/// robot: the robot frame R, metres). Three floats per vertex, three vertices per triangle.
struct MeshPart {
  std::string node;      ///< name of the top-level node it hangs under (e.g. "wheel_left")
  std::string material;  ///< the material's name
  Rgba diffuse{0.7f, 0.7f, 0.7f, 1.0f};  ///< diffuse colour; alpha is the material's opacity
  Rgba specular{0.0f, 0.0f, 0.0f, 1.0f};
  float shininess = 0.0f;        ///< specular exponent, [0, 128]
  std::vector<float> positions;  ///< x, y, z per vertex, m
  std::vector<float> normals;    ///< unit normal per vertex
  Eigen::AlignedBox3d bounds;    ///< of the positions

  std::size_t triangle_count() const { return positions.size() / 9; }
};

/// A loaded mesh file.
struct Mesh {
  std::string path;             ///< as given to LoadMesh
  std::vector<MeshPart> parts;  ///< in file order
  Eigen::AlignedBox3d bounds;   ///< of all parts

  /// Bounds of the parts under top-level node `node` (empty if there is none).
  Eigen::AlignedBox3d NodeBounds(const std::string& node) const;
  /// Names of the top-level nodes with triangles, in file order, each once.
  std::vector<std::string> NodeNames() const;
  std::size_t triangle_count() const;
};

/// A mesh or why there is none.
struct MeshLoadResult {
  std::shared_ptr<const Mesh> mesh;  ///< null on error
  std::string error;  ///< "mesh FILE: why" (assimp's message included), empty on success
  bool ok() const { return mesh != nullptr; }
};

/// Reads `path` with assimp (triangulated; normals generated where the file has none). A file
/// that is missing, unreadable, malformed or has no triangles gives an error, never a crash.
MeshLoadResult LoadMesh(const std::string& path);

/// Loads each mesh file once and hands out shared, immutable meshes; a file whose modification
/// time changed is read again. Failed loads are not kept. Thread-safe.
class MeshCache {
 public:
  /// The mesh of `path`, from the cache or read now.
  MeshLoadResult Get(const std::string& path);
  /// Number of meshes held.
  std::size_t size() const;
  void Clear();

 private:
  struct Entry {
    std::shared_ptr<const Mesh> mesh;
    std::filesystem::file_time_type mtime;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace twistbench::render
