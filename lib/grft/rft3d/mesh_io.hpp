// Reading triangle meshes (STL, ASCII or binary, and Wavefront OBJ) with
// Assimp, for bodies from CAD: vertices joined, faces triangulated, checked
// closed and manifold, scaled to metres.
#pragma once

#include <filesystem>

#include "grft/rft3d/body.hpp"

namespace grft::rft3d {

struct MeshReadOptions {
  /// Factor from the file's length unit to metres (CAD files are often in
  /// mm: 1e-3).
  double scale_to_m = 1.0;
  /// Refine after reading so that no edge is longer than this [m]; <= 0:
  /// keep the file's triangles.
  double max_edge_m = 0.0;
  /// Refuse open or non-manifold meshes (CheckClosedManifold).
  bool require_closed = true;
};

/// Reads an .stl or .obj file; throws grft::Error naming the file for a
/// missing or unreadable file, an unknown extension, a file with no
/// triangles, a non-finite vertex, a zero-area triangle, or (with
/// require_closed) an open or non-manifold surface.
Body ReadMeshBody(const std::filesystem::path& path, const MeshReadOptions& options = {});

}  // namespace grft::rft3d
