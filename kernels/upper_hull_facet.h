// SPDX-License-Identifier: GPL-3.0-or-later
// The facet of a point set's upper convex hull above a point of the plane: the lowest plane on
// or above every point, at that point. A linear program in the plane's three coefficients,
// solved by the simplex method over triangles of the points, without building the hull.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>

namespace plinth {

/// A plane z = a x + b y + c through three of the points, on or above all of them.
struct UpperFacet {
  std::array<int32_t, 3> corners{};  ///< indices of three points on it whose (x, y) hold g
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, pointing up (z > 0)
  double height = 0;  ///< the plane's z at g: the upper hull's height there
};

/// The upper hull's facet above g (x, y) of `points` (x, y, z): the plane minimising its height
/// at g subject to lying on or above every point, within a relative 1e-12 of their extent.
/// Where g lies on an edge or corner between facets, the height is the same for each and the
/// facet is one of them. Empty when g lies outside the points' (x, y) hull, or that hull has no
/// area.
///
/// Each step takes the point farthest above the current triangle's plane into the triangle in
/// place of the corner that keeps g inside: the height at g never falls. A degenerate run (g on
/// a triangle's edge can stall the steps) longer than max_steps falls back to building the 3D
/// hull and taking its facet above g; expected steps are few (under 10 on a few hundred
/// points).
std::optional<UpperFacet> upper_hull_facet(std::span<const Eigen::Vector3d> points,
                                           const Eigen::Vector2d& g, int max_steps = 64);

}  // namespace plinth
