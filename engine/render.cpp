// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/error.h"
#include "kernels/parallel_for.h"
#include "kernels/ray_scene.h"

namespace plinth {
namespace {

// a distinct, light colour for cluster `id` (HSV with the golden-ratio hue sequence)
Eigen::Vector3d cluster_colour(int32_t id) {
  if (id < 0) {
    return {0.6, 0.6, 0.6};
  }
  const double h = std::fmod(id * 0.6180339887498949, 1.0) * 6.0;
  const double s = 0.55, v = 0.95;
  const double c = v * s;
  const double x = c * (1 - std::abs(std::fmod(h, 2.0) - 1));
  Eigen::Vector3d rgb;
  switch (int(h)) {
    case 0:
      rgb = {c, x, 0};
      break;
    case 1:
      rgb = {x, c, 0};
      break;
    case 2:
      rgb = {0, c, x};
      break;
    case 3:
      rgb = {0, x, c};
      break;
    case 4:
      rgb = {x, 0, c};
      break;
    default:
      rgb = {c, 0, x};
      break;
  }
  return rgb.array() + (v - c);
}

constexpr int32_t kLightGrey = -2;  // the face colour id of an environment around a placement

}  // namespace

Image render_clusters(const Mesh& mesh, const std::vector<int32_t>& face_cluster,
                      const RenderOptions& options) {
  Image image;
  image.width = options.width;
  image.height = options.height;
  image.bgr.assign(size_t(options.width) * size_t(options.height) * 3, 255);
  if (mesh.F.rows() == 0) {
    return image;
  }

  // camera frame: looking along d, right and up across the image
  const Eigen::Vector3d d = options.view_W.normalized();
  Eigen::Vector3d right = d.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-9) {
    right = Eigen::Vector3d::UnitX();
  }
  right.normalize();
  const Eigen::Vector3d up = right.cross(d);

  // fit the model's projection (or the focus box's), 5% margin, square pixels
  const Eigen::Vector3d lo =
      options.focus_W ? options.focus_W->min() : mesh.V.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi =
      options.focus_W ? options.focus_W->max() : mesh.V.colwise().maxCoeff().transpose();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-9);
  double x_ext = 0, y_ext = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(),
                            corner & 4 ? hi.z() : lo.z());
    x_ext = std::max(x_ext, std::abs((p - centre).dot(right)));
    y_ext = std::max(y_ext, std::abs((p - centre).dot(up)));
  }
  const double pixel = 1.1 * std::max(2 * x_ext / options.width, 2 * y_ext / options.height);

  // one ray per pixel, rows in parallel
  const RayScene scene(mesh.V, mesh.F);
  parallel_for(0, options.height, [&](int row) {
    for (int col = 0; col < options.width; ++col) {
      const Eigen::Vector3d origin = centre + (col + 0.5 - 0.5 * options.width) * pixel * right +
                                     (0.5 * options.height - row - 0.5) * pixel * up -
                                     2 * radius * d;
      const RayScene::Hit hit = scene.intersect(origin, d);
      if (hit.face < 0) {
        continue;
      }
      // two-sided Lambert from the view direction, with some ambient light
      const double light = 0.35 + 0.65 * std::abs(hit.n.dot(d));
      const int32_t id = face_cluster[size_t(hit.face)];
      const Eigen::Vector3d rgb =
          light * (id == kLightGrey ? Eigen::Vector3d(0.85, 0.85, 0.85) : cluster_colour(id));
      uint8_t* px = &image.bgr[(size_t(row) * size_t(options.width) + size_t(col)) * 3];
      for (int k = 0; k < 3; ++k) {
        px[2 - k] = uint8_t(std::lround(std::clamp(rgb[k], 0.0, 1.0) * 255));
      }
    }
  });
  return image;
}

Image render_placement(const Mesh& env, const Mesh& object,
                       const std::vector<Eigen::Isometry3d>& X_WO, const RenderOptions& options) {
  // one mesh: the environment's faces light grey, each placed object's its own colour
  const Eigen::Index nv = env.V.rows(), nf = env.F.rows();
  const Eigen::Index ov = object.V.rows(), of = object.F.rows();
  const Eigen::Index poses = Eigen::Index(X_WO.size());
  Mesh scene;
  scene.V.resize(nv + poses * ov, 3);
  scene.F.resize(nf + poses * of, 3);
  scene.V.topRows(nv) = env.V;
  scene.F.topRows(nf) = env.F;
  std::vector<int32_t> colour(size_t(nf + poses * of), kLightGrey);
  Eigen::AlignedBox3d placed;
  for (Eigen::Index k = 0; k < poses; ++k) {
    for (Eigen::Index v = 0; v < ov; ++v) {
      const Eigen::Vector3d p_W = X_WO[size_t(k)] * Eigen::Vector3d(object.V.row(v).transpose());
      scene.V.row(nv + k * ov + v) = p_W.transpose();
      placed.extend(p_W);
    }
    scene.F.middleRows(nf + k * of, of) = object.F.array() + int32_t(nv + k * ov);
    std::fill(colour.begin() + nf + k * of, colour.begin() + nf + (k + 1) * of,
              int32_t(k == 0 ? 1 : 2));
  }
  // the view: the objects and three times their size around them
  RenderOptions o = options;
  if (!o.focus_W && poses > 0) {
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(placed.sizes().maxCoeff());
    o.focus_W = Eigen::AlignedBox3d(placed.min() - margin, placed.max() + margin);
  }
  return render_clusters(scene, colour, o);
}

void write_png(const std::string& path, const Image& image) {
  const cv::Mat mat(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.bgr.data()));
  bool ok = false;
  const std::string tmp = path + ".tmp.png";
  try {
    ok = cv::imwrite(tmp, mat);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path, "cannot write the PNG file");
  }
}

}  // namespace plinth
