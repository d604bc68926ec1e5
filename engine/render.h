// SPDX-License-Identifier: GPL-3.0-or-later
// Pictures of models: ray-traced with Embree, written as PNG with OpenCV.
#pragma once

#include <Eigen/Core>
#include <cstdint>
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
};

/// Each cluster in its own colour (hues spread by the golden ratio), shaded by the angle to the
/// view, on white. face_cluster: #F cluster ids (any non-negative ints; -1 draws grey).
Image render_clusters(const Mesh& mesh, const std::vector<int32_t>& face_cluster,
                      const RenderOptions& options = {});

/// Write an image as PNG; throws InputError naming `path` when it cannot be written.
void write_png(const std::string& path, const Image& image);

}  // namespace plinth
