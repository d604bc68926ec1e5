// SPDX-License-Identifier: GPL-3.0-or-later
// Pictures of models: ray-traced with Embree, written as PNG with OpenCV.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/mesh.h"

namespace plinth {

/// An 8-bit colour image, rows top to bottom, 3 bytes per pixel in B, G, R order.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> bgr;  ///< width * height * 3
};

/// How to look at a model: an orthographic camera looking along `view_W`, fitted to the model.
struct RenderOptions {
  int width = 800;
  int height = 600;
  Eigen::Vector3d view_W = Eigen::Vector3d(-1.0, 1.3, -0.9);  ///< from the camera into the scene
  /// When set: the camera fits this box of W (and sees only what lies within its size of it)
  /// instead of the whole model.
  std::optional<Eigen::AlignedBox3d> focus_W;
};

/// Each cluster in its own colour (hues spread by the golden ratio), shaded by the angle to the
/// view, on white. face_cluster: #F cluster ids (any non-negative ints; -1 draws grey).
Image render_clusters(const Mesh& mesh, const std::vector<int32_t>& face_cluster,
                      const RenderOptions& options = {});

/// A placement's picture: the environment `env` in light grey and the object at each pose of
/// X_WO (#P poses of its frame O in W) in colour (the first in one, the others in another), the
/// view fitted (unless options.focus_W says otherwise) to the placed objects and three times
/// their size around them.
Image render_placement(const Mesh& env, const Mesh& object,
                       const std::vector<Eigen::Isometry3d>& X_WO,
                       const RenderOptions& options = {});

/// Write an image as PNG; throws InputError naming `path` when it cannot be written.
void write_png(const std::string& path, const Image& image);

}  // namespace plinth
