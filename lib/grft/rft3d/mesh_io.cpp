#include "grft/rft3d/mesh_io.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>

#include "grft/core/error.hpp"

namespace grft::rft3d {

namespace {

/// Assimp's message on one line (newlines escaped as \n).
std::string OneLine(const char* message) {
  std::string out;
  for (const char* c = message; c && *c; ++c) {
    if (*c == '\n')
      out += "\\n";
    else if (*c != '\r')
      out += *c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out.empty() ? std::string("unknown error") : out;
}

/// Vertices joined by exact position (as Assimp's floats). STL has no
/// connectivity, and Assimp's aiProcess_JoinIdenticalVertices keeps apart
/// vertices whose other attributes differ (an STL corner carries each
/// facet's normal), and each mesh of a scene has its own vertices: without
/// this a closed STL would read as a soup of open triangles.
class Welder {
 public:
  int Index(const aiVector3D& p) {
    // + 0.0f maps −0 to +0 so both zeros join.
    const std::array<float, 3> key{p.x + 0.0f, p.y + 0.0f, p.z + 0.0f};
    std::array<std::uint32_t, 3> bits{};
    std::memcpy(bits.data(), key.data(), sizeof bits);
    const auto [it, inserted] = index_.try_emplace(Key{bits}, static_cast<int>(points_.size()));
    if (inserted) points_.push_back(key);
    return it->second;
  }
  const std::vector<std::array<float, 3>>& points() const { return points_; }

 private:
  struct Key {
    std::array<std::uint32_t, 3> bits;
    bool operator==(const Key& o) const { return bits == o.bits; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (const std::uint32_t b : k.bits) h = (h ^ b) * 1099511628211ull;
      return static_cast<std::size_t>(h);
    }
  };
  std::unordered_map<Key, int, Hash> index_;
  std::vector<std::array<float, 3>> points_;
};

/// Appends one mesh's triangles (vertices transformed and welded) to
/// `triangles`; faces that are not triangles (points, lines) are counted in
/// `skipped`.
void Append(const aiMesh& mesh, const aiMatrix4x4& transform, Welder& welder,
            std::vector<std::array<int, 3>>& triangles, long& skipped) {
  std::vector<int> index(mesh.mNumVertices);
  for (unsigned v = 0; v < mesh.mNumVertices; ++v)
    index[v] = welder.Index(transform * mesh.mVertices[v]);
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) {  // points and lines (Triangulate split the polygons)
      ++skipped;
      continue;
    }
    triangles.push_back(
        {index[face.mIndices[0]], index[face.mIndices[1]], index[face.mIndices[2]]});
  }
}

/// Every mesh instance under `node`, with the transforms accumulated from the
/// root (identity for STL and OBJ), merged into one triangle list.
void Collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, Welder& welder,
             std::vector<std::array<int, 3>>& triangles, long& skipped) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m)
    Append(*scene.mMeshes[node.mMeshes[m]], transform, welder, triangles, skipped);
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    Collect(scene, *node.mChildren[c], transform, welder, triangles, skipped);
}

}  // namespace

Body ReadMeshBody(const std::filesystem::path& path, const MeshReadOptions& options) {
  const std::string file = path.string();
  if (!(options.scale_to_m > 0) || !std::isfinite(options.scale_to_m))
    throw Error(file + ": scale_to_m = " + FormatNumber(options.scale_to_m) +
                " must be positive and finite");
  if (std::isnan(options.max_edge_m) || std::isinf(options.max_edge_m))
    throw Error(file + ": max_edge_m = " + FormatNumber(options.max_edge_m) +
                " m must be finite (<= 0: no refinement)");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(file + ": no such mesh file");
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(file + ": not a regular file");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".stl" && ext != ".obj")
    throw Error(file + ": unknown mesh file extension \"" + path.extension().string() +
                "\" (use .stl or .obj)");

  // Triangulate (OBJ polygons) and join identical vertices; nothing that
  // generates, fixes or flips normals or winding: the file's vertex order is
  // the orientation CheckClosedManifold checks. Assimp logs nothing unless a
  // DefaultLogger is created, which grft never does.
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene) throw Error(file + ": cannot read the mesh: " + OneLine(importer.GetErrorString()));

  Welder welder;
  Mesh mesh;
  long skipped = 0;
  if (scene->mRootNode) {
    Collect(*scene, *scene->mRootNode, aiMatrix4x4(), welder, mesh.triangles, skipped);
  } else {  // no node hierarchy: every mesh once, untransformed
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
      Append(*scene->mMeshes[m], aiMatrix4x4(), welder, mesh.triangles, skipped);
  }
  if (mesh.triangles.empty())
    throw Error(file + ": the file contains no triangles" +
                (skipped > 0 ? " (" + std::to_string(skipped) + " points or lines only)" : ""));
  mesh.vertices.reserve(welder.points().size());
  for (const auto& p : welder.points())
    mesh.vertices.push_back(options.scale_to_m * Vec3(p[0], p[1], p[2]));

  const std::string name = "mesh " + path.filename().string() + " (" +
                           std::to_string(mesh.triangles.size()) + " triangles)";
  // Indices, finite vertices, zero-area triangles (naming the triangle).
  Body body = BodyFromMesh(std::move(mesh), name, file);
  if (options.require_closed) CheckClosedManifold(body.mesh, file);
  if (options.max_edge_m > 0) {
    Mesh refined = RefineMesh(body.mesh, options.max_edge_m);
    const std::string refined_name =
        name + ", refined to edges <= " + FormatNumber(options.max_edge_m * 1e3) + " mm";
    body = BodyFromMesh(std::move(refined), refined_name, file);
  }
  return body;
}

}  // namespace grft::rft3d
