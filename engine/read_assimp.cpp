// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_assimp.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>

#include "engine/error.h"

namespace plinth {
namespace {

// append every mesh instance below `node` as a part, with the accumulated transform
void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& X_WParent, Soup& soup,
             int64_t& file_face, const std::string& path) {
  const aiMatrix4x4 X_WN = X_WParent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    SoupPart part;
    part.name = node->mName.length > 0 ? node->mName.C_Str() : mesh->mName.C_Str();
    if (part.name.empty()) {
      part.name = "mesh" + std::to_string(node->mMeshes[m]);
    }

    // positions in the file's root frame
    part.V.resize(mesh->mNumVertices, 3);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = X_WN * mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw InputError(path, "mesh '" + part.name + "' vertex " + std::to_string(v) +
                                   " has a non-finite coordinate");
      }
      part.V.row(v) << p.x, p.y, p.z;
    }

    // polygons only; indices checked again, assimp merely logs some bad ones
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) {
        continue;
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          throw InputError(path, "mesh '" + part.name + "' face " + std::to_string(f) +
                                     " refers to vertex " + std::to_string(face.mIndices[k]) +
                                     ", but the mesh has " + std::to_string(mesh->mNumVertices));
        }
        part.poly_indices.push_back(static_cast<int32_t>(face.mIndices[k]));
      }
      part.poly_offsets.push_back(static_cast<int64_t>(part.poly_indices.size()));
      part.file_face.push_back(file_face++);
    }
    soup.parts.push_back(std::move(part));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    collect(scene, node->mChildren[c], X_WN, soup, file_face, path);
  }
}

}  // namespace

Soup read_assimp(const std::string& path) {
  Assimp::Importer importer;
  // keep the file's own axes: assimp would turn Z_UP Collada scenes to Y up (units still apply)
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // keep assimp from dropping points and lines silently only to meet them again here
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (!scene) {
    std::string why = importer.GetErrorString();
    if (why.empty()) {
      why = "assimp could not read it";
    }
    throw InputError(path, why);
  }
  if (!scene->mRootNode) {
    throw InputError(path, "the file has no scene graph");
  }

  Soup soup;
  soup.format = "assimp";
  int64_t file_face = 0;
  collect(scene, scene->mRootNode, aiMatrix4x4(), soup, file_face, path);

  // no polygons at all: the vertices are an unorganized point cloud
  int64_t faces = 0;
  int64_t vertices = 0;
  for (const SoupPart& p : soup.parts) {
    faces += static_cast<int64_t>(p.num_faces());
    vertices += p.V.rows();
  }
  if (faces == 0 && vertices > 0) {
    SoupPart cloud;
    cloud.name = "points";
    cloud.V.resize(vertices, 3);
    Eigen::Index row = 0;
    for (const SoupPart& p : soup.parts) {
      cloud.V.middleRows(row, p.V.rows()) = p.V;
      row += p.V.rows();
    }
    soup.parts.assign(1, std::move(cloud));
    soup.is_cloud = true;
    soup.cloud_width = vertices;
    soup.cloud_height = 1;
  }
  if (vertices == 0) {
    throw InputError(path, "the file holds no mesh with vertices");
  }
  return soup;
}

}  // namespace plinth
