// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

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

  /// Closest hit of the ray origin + t dir, t in [0, t_max]; dir need not be unit length (t is
  /// then in units of |dir|).
  Hit intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                double t_max = std::numeric_limits<double>::infinity()) const;

 private:
  RTCScene scene_ = nullptr;
};

}  // namespace plinth
