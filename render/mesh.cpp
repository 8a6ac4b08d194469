#include "render/mesh.hpp"

#include <algorithm>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace twistbench::render {

namespace {

Rgba ToRgba(const aiColor4D& c) { return {c.r, c.g, c.b, c.a}; }

// material colours and name; assimp's defaults where the file gives none
void ReadMaterial(const aiMaterial* m, MeshPart* part) {
  if (m == nullptr) return;
  aiString name;
  if (m->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) part->material = name.C_Str();
  aiColor4D c;
  if (m->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) part->diffuse = ToRgba(c);
  if (m->Get(AI_MATKEY_COLOR_SPECULAR, c) == AI_SUCCESS) part->specular = ToRgba(c);
  float opacity = 1.0f;
  if (m->Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) part->diffuse.a = opacity;
  float shininess = 0.0f;
  if (m->Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS) {
    part->shininess = std::clamp(shininess, 0.0f, 128.0f);
  }
}

// appends the triangles of `mesh`, transformed by `X` (node to file frame)
void AppendTriangles(const aiMesh* mesh, const aiMatrix4x4& X, MeshPart* part) {
  aiMatrix3x3 normal_X(X);
  normal_X.Inverse().Transpose();
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines
    for (unsigned k = 0; k < 3; ++k) {
      const unsigned i = face.mIndices[k];
      if (i >= mesh->mNumVertices) continue;
      const aiVector3D p = X * mesh->mVertices[i];
      aiVector3D n = mesh->HasNormals() ? normal_X * mesh->mNormals[i] : aiVector3D(0, 0, 1);
      n.NormalizeSafe();
      part->positions.insert(part->positions.end(), {p.x, p.y, p.z});
      part->normals.insert(part->normals.end(), {n.x, n.y, n.z});
      part->bounds.extend(Eigen::Vector3d(p.x, p.y, p.z));
    }
  }
}

// walks the node tree; `top` is the name of the top-level node the walk is under
void Collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& X_parent,
             const std::string& top, Mesh* out) {
  const aiMatrix4x4 X = X_parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const unsigned index = node->mMeshes[k];
    if (index >= scene->mNumMeshes) continue;
    const aiMesh* mesh = scene->mMeshes[index];
    MeshPart part;
    part.node = top;
    if (scene->mMaterials != nullptr && mesh->mMaterialIndex < scene->mNumMaterials) {
      ReadMaterial(scene->mMaterials[mesh->mMaterialIndex], &part);
    }
    AppendTriangles(mesh, X, &part);
    if (part.positions.empty()) continue;
    out->bounds.extend(part.bounds);
    out->parts.push_back(std::move(part));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    const aiNode* child = node->mChildren[c];
    Collect(scene, child, X, node == scene->mRootNode ? child->mName.C_Str() : top, out);
  }
}

}  // namespace

Eigen::AlignedBox3d Mesh::NodeBounds(const std::string& node) const {
  Eigen::AlignedBox3d box;
  for (const MeshPart& p : parts) {
    if (p.node == node) box.extend(p.bounds);
  }
  return box;
}

std::vector<std::string> Mesh::NodeNames() const {
  std::vector<std::string> names;
  for (const MeshPart& p : parts) {
    if (std::find(names.begin(), names.end(), p.node) == names.end()) names.push_back(p.node);
  }
  return names;
}

std::size_t Mesh::triangle_count() const {
  std::size_t n = 0;
  for (const MeshPart& p : parts) n += p.triangle_count();
  return n;
}

MeshLoadResult LoadMesh(const std::string& path) {
  MeshLoadResult result;
  // a missing file gets the system's reason, which says more than assimp's
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    result.error = "mesh " + path + ": " +
                   (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
    return result;
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_GenNormals |
                                  aiProcess_ValidateDataStructure | aiProcess_SortByPType);
  if (scene == nullptr) {
    result.error = "mesh " + path + ": assimp cannot read it: " + importer.GetErrorString();
    return result;
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr) {
    result.error = "mesh " + path + ": assimp read an incomplete scene (broken file?)";
    return result;
  }
  auto mesh = std::make_shared<Mesh>();
  mesh->path = path;
  Collect(scene, scene->mRootNode, aiMatrix4x4(), scene->mRootNode->mName.C_Str(), mesh.get());
  if (mesh->parts.empty()) {
    result.error = "mesh " + path + ": no triangles in it (broken or empty file?)";
    return result;
  }
  result.mesh = std::move(mesh);
  return result;
}

MeshLoadResult MeshCache::Get(const std::string& path) {
  std::error_code ec;
  const auto mtime = std::filesystem::last_write_time(path, ec);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(path);
    if (it != entries_.end() && !ec && it->second.mtime == mtime) {
      return MeshLoadResult{it->second.mesh, {}};
    }
  }
  // read outside the lock; two threads may both read a new file, the last one is kept
  MeshLoadResult r = LoadMesh(path);
  std::lock_guard<std::mutex> lock(mutex_);
  if (r.ok()) {
    entries_[path] = Entry{r.mesh, mtime};
  } else {
    entries_.erase(path);
  }
  return r;
}

std::size_t MeshCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

void MeshCache::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
}

}  // namespace twistbench::render
