#include "dem/geometry/mesh_io.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <map>

#include "dem/core/error.h"
#include "dem/io/atomic_file.h"

namespace dem::geometry {

TriangleMesh read_mesh(const std::filesystem::path& path, real scale) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(cat(path.string(), ": no such mesh file"));
  Assimp::Importer importer;
  // Only points and lines are dropped; polygons are triangulated, duplicates welded.
  // STL stores a normal per face, so vertices are only joined once normals are removed.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS);
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_RemoveComponent | aiProcess_Triangulate |
                         aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene) throw InputError(cat(path.string(), ": cannot read mesh: ", importer.GetErrorString()));
  TriangleMesh mesh;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[k];
    if (!(m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const index_t offset = index_t(mesh.vertices.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v)
      mesh.vertices.emplace_back(scale * m->mVertices[v].x, scale * m->mVertices[v].y,
                                 scale * m->mVertices[v].z);
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back(
          {offset + face.mIndices[0], offset + face.mIndices[1], offset + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty()) throw InputError(cat(path.string(), ": the file holds no triangles"));
  // Weld vertices with identical coordinates (also across meshes of one file) and drop
  // triangles that collapse.
  std::map<std::array<real, 3>, index_t> unique;
  std::vector<index_t> map(mesh.vertices.size());
  std::vector<Vec3> welded;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const std::array<real, 3> key{mesh.vertices[v].x(), mesh.vertices[v].y(), mesh.vertices[v].z()};
    auto [it, inserted] = unique.emplace(key, index_t(welded.size()));
    if (inserted) welded.push_back(mesh.vertices[v]);
    map[v] = it->second;
  }
  std::vector<std::array<index_t, 3>> triangles;
  for (auto t : mesh.triangles) {
    for (auto& i : t) i = map[i];
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) triangles.push_back(t);
  }
  mesh.vertices = std::move(welded);
  mesh.triangles = std::move(triangles);
  return mesh;
}

void write_binary_stl(const TriangleMesh& mesh, const std::filesystem::path& path, real scale) {
  // A one-mesh scene for Assimp's "stlb" exporter (the scene owns and frees everything).
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh*[1]{new aiMesh()};
  aiMesh* m = scene.mMeshes[0];
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = unsigned(mesh.vertices.size());
  m->mVertices = new aiVector3D[mesh.vertices.size()];
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    m->mVertices[v] = aiVector3D(ai_real(scale * mesh.vertices[v].x()),
                                 ai_real(scale * mesh.vertices[v].y()),
                                 ai_real(scale * mesh.vertices[v].z()));
  m->mNumFaces = unsigned(mesh.triangles.size());
  m->mFaces = new aiFace[mesh.triangles.size()];
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    aiFace& face = m->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3]{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2]};
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, "stlb");
  if (!blob) throw InputError(cat(path.string(), ": STL export failed: ", exporter.GetErrorString()));
  io::write_atomically(
      path, [&](std::ostream& out) { out.write(static_cast<const char*>(blob->data), std::streamsize(blob->size)); },
      true);
}

}  // namespace dem::geometry
