// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "kernels/mesh_types.h"

// Embree's handles, without its headers
using RTCDevice = struct RTCDeviceTy*;
using RTCScene = struct RTCSceneTy*;

namespace plinth {

/// The process's one Embree device (created on first use; Embree wants one per process).
RTCDevice embree_device();

/// A triangle mesh as an Embree scene, built and committed once; queries may run from many
/// threads at once (never while building).
class RayScene {
 public:
  /// The closest hit of a ray.
  struct Hit {
    int32_t face = -1;                                   ///< triangle index, -1 for a miss
    double t = std::numeric_limits<double>::infinity();  ///< distance along the ray's direction
    Eigen::Vector3d n = Eigen::Vector3d::Zero();  ///< unit geometric normal, as the face winds
  };

  /// Build the scene of V (#V by 3) and F (#F by 3). Coordinates become single precision.
  RayScene(const MatX3d& V, const MatX3i& F);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Embree's scene, for callers that trace it directly (benchmarks).
  RTCScene handle() const { return scene_; }

  /// Closest hit of the ray origin + t dir, t in [0, t_max]; dir need not be unit length (t is
  /// then in units of |dir|).
  Hit intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                double t_max = std::numeric_limits<double>::infinity()) const;

  /// A ray of a batch: origin + t dir for t in [0, t_max], single precision as Embree takes it.
  struct Ray {
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    Eigen::Vector3f dir = Eigen::Vector3f::UnitZ();
    float t_max = std::numeric_limits<float>::infinity();
  };
  /// The closest hit of a batch ray.
  struct BatchHit {
    int32_t face = -1;  ///< -1 for a miss
    float t = std::numeric_limits<float>::infinity();
  };

  /// Closest hits of many rays at once, traced 16 at a time (rtcIntersect16); hits.size() must
  /// equal rays.size().
  void intersect(std::span<const Ray> rays, std::span<BatchHit> hits) const;

  /// Every face the ray origin + t dir crosses for t in (0, t_max], nearest first (repeated
  /// closest-hit queries, each starting just past the last hit); at most max_hits of them.
  void all_hits(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                int max_hits, std::vector<int32_t>& faces) const;

  /// The point of the surface closest to a query point.
  struct Closest {
    int32_t face = -1;  ///< -1 when no face is within the radius
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    double distance = std::numeric_limits<double>::infinity();
  };

  /// The closest point of the mesh to p within `radius` (an Embree point query).
  Closest closest_point(const Eigen::Vector3d& p, double radius) const;

 private:
  RTCScene scene_ = nullptr;
  const float* vertices_ = nullptr;    // Embree's vertex buffer, 3 floats per vertex
  const unsigned* indices_ = nullptr;  // Embree's index buffer, 3 per triangle
};

/// The point of triangle (a, b, c) closest to p (by its Voronoi regions).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace plinth
