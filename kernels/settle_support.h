// SPDX-License-Identifier: GPL-3.0-or-later
// Where a rigid object set down on a plane comes to rest on its own lowest points: the facet
// of their upper convex hull (depth below the object's reference plane as height) above the
// gravity line. A scanned base a hair off its fitted plane rocks onto its rim; a curved patch
// rocks until its lowest strip is under the centre of mass, or past it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth {

/// The support an object settles onto.
struct SettledSupport {
  std::vector<int32_t> points;  ///< indices of the points within tolerance of the rest plane
  double tilt = 0;              ///< the rest plane's angle to the reference plane, radians
  bool over = false;  ///< the gravity line meets the points' hull (else points: the deepest)
};

/// points: (x, y) in the support plane and the object's depth h below its reference plane there
/// (the deepest touches first); g: where the gravity line through the centre of mass meets the
/// plane; tolerance: how far off the rest plane a point still touches, metres; max_rock: a
/// point beyond the support's hull, at distance d from it and `above` the rest plane, is
/// support too when above <= tolerance + d tan(max_rock) (the object tipping over that edge
/// meets it within max_rock), radians. Points all within tolerance of one height are the
/// support at tilt 0; with g outside their hull, the support is the deepest points (tilt 0,
/// over false).
SettledSupport settle_support(std::span<const Eigen::Vector3d> points, const Eigen::Vector2d& g,
                              double tolerance, double max_rock);

}  // namespace plinth
