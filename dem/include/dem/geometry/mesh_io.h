#pragma once
// Mesh files through Assimp: read any surface format Assimp knows (ASCII and binary STL from
// scanners, OBJ, PLY, OFF, ...) into one welded TriangleMesh; write binary STL (atomically).
// Coordinates are taken as they are in the file; the callers state the unit (the grain library
// of meshes/coke is in millimetres).
#include <filesystem>

#include "dem/geometry/triangle_mesh.h"

namespace dem::geometry {

/// Reads all meshes of the file, triangulated, with identical vertices joined, into one mesh
/// (coordinates multiplied by `scale`). Throws InputError (file and Assimp's message) if the
/// file cannot be read or holds no triangles.
TriangleMesh read_mesh(const std::filesystem::path& path, real scale = 1);

/// Writes binary STL (coordinates multiplied by `scale`), atomically.
void write_binary_stl(const TriangleMesh& mesh, const std::filesystem::path& path, real scale = 1);

}  // namespace dem::geometry
