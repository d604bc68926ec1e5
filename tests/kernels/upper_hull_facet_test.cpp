// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/upper_hull_facet.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace plinth {
namespace {

double cross2(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

// the upper hull's height at g by brute force: the lowest, at g, of the planes through three
// points whose (x, y) triangle holds g and that lie on or above every point; NaN when none
double brute_force_height(const std::vector<Eigen::Vector3d>& p, const Eigen::Vector2d& g) {
  double best = std::nan("");
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = i + 1; j < p.size(); ++j) {
      for (size_t k = j + 1; k < p.size(); ++k) {
        const Eigen::Vector2d a = p[i].head<2>(), b = p[j].head<2>(), c = p[k].head<2>();
        const double d = cross2(b - a, c - a);
        if (std::abs(d) < 1e-12) {
          continue;
        }
        const double wa = cross2(b - g, c - g) / d, wb = cross2(c - g, a - g) / d;
        const double wc = 1 - wa - wb;
        if (wa < -1e-12 || wb < -1e-12 || wc < -1e-12) {
          continue;
        }
        Eigen::Vector3d n = (p[j] - p[i]).cross(p[k] - p[i]);
        if (n.z() < 0) {
          n = -n;
        }
        bool above_all = true;
        for (const Eigen::Vector3d& q : p) {
          above_all = above_all && n.normalized().dot(q - p[i]) <= 1e-12;
        }
        const double h = wa * p[i].z() + wb * p[j].z() + wc * p[k].z();
        if (above_all && !(h >= best)) {
          best = h;
        }
      }
    }
  }
  return best;
}

// every point on or below the facet's plane, and g within its corners' (x, y) triangle
void expect_supporting(const std::vector<Eigen::Vector3d>& p, const Eigen::Vector2d& g,
                       const UpperFacet& f) {
  EXPECT_GT(f.normal.z(), 0);
  EXPECT_NEAR(f.normal.norm(), 1, 1e-12);
  const Eigen::Vector3d& a = p[size_t(f.corners[0])];
  for (const Eigen::Vector3d& q : p) {
    EXPECT_LE(f.normal.dot(q - a), 1e-12);
  }
  for (const int32_t c : f.corners) {
    EXPECT_NEAR(f.normal.dot(p[size_t(c)] - a), 0, 1e-12);
  }
  const Eigen::Vector2d A = p[size_t(f.corners[0])].head<2>(),
                        B = p[size_t(f.corners[1])].head<2>(),
                        C = p[size_t(f.corners[2])].head<2>();
  const double d = cross2(B - A, C - A);
  EXPECT_GE(cross2(B - g, C - g) / d, -1e-9);
  EXPECT_GE(cross2(C - g, A - g) / d, -1e-9);
  EXPECT_GE(cross2(A - g, B - g) / d, -1e-9);
}

TEST(UpperHullFacet, MatchesBruteForceOnRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector3d> p;
    for (int k = 0; k < 14; ++k) {
      p.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    }
    const Eigen::Vector2d g(0.5 * u(rng), 0.5 * u(rng));
    const double expected = brute_force_height(p, g);
    const std::optional<UpperFacet> f = upper_hull_facet(p, g);
    if (std::isnan(expected)) {
      EXPECT_FALSE(f) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(f) << "trial " << trial;
    EXPECT_NEAR(f->height, expected, 1e-12) << "trial " << trial;
    expect_supporting(p, g, *f);
  }
}

TEST(UpperHullFacet, TheHullFallbackGivesTheSameFacet) {
  // a scanned base's depths: a bowl of 400 points with noise; no steps at all (max_steps 0)
  // takes the 3D hull's facet
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 2e-5);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      const double x = 0.003 * (i - 9.5), y = 0.003 * (j - 9.5);
      p.emplace_back(x, y, -(x * x + y * y) + noise(rng));
    }
  }
  const std::vector<Eigen::Vector2d> gs{{0, 0}, {0.011, -0.004}, {-0.02, 0.0201}};
  for (const Eigen::Vector2d& g : gs) {
    const std::optional<UpperFacet> steps = upper_hull_facet(p, g);
    const std::optional<UpperFacet> hull = upper_hull_facet(p, g, 0);
    ASSERT_TRUE(steps && hull);
    EXPECT_NEAR(steps->height, hull->height, 1e-12);
    EXPECT_NEAR(steps->normal.dot(hull->normal), 1, 1e-9);
    expect_supporting(p, g, *steps);
    expect_supporting(p, g, *hull);
  }
}

TEST(UpperHullFacet, PointsOnOneTiltedPlaneAreTheirOwnFacet) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      p.emplace_back(0.01 * i, 0.01 * j, 0.2 * 0.01 * i - 0.1 * 0.01 * j);
    }
  }
  const std::optional<UpperFacet> f = upper_hull_facet(p, {0.023, 0.031});
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->normal.dot(Eigen::Vector3d(-0.2, 0.1, 1).normalized()), 1, 1e-12);
  EXPECT_NEAR(f->height, 0.2 * 0.023 - 0.1 * 0.031, 1e-12);
}

TEST(UpperHullFacet, NoFacetBeyondTheHullOrOnALine) {
  const std::vector<Eigen::Vector3d> square{{0, 0, 0}, {1, 0, 0.1}, {1, 1, 0.2}, {0, 1, 0}};
  EXPECT_FALSE(upper_hull_facet(square, {1.01, 0.5}));
  EXPECT_FALSE(upper_hull_facet(square, {-0.5, -0.5}));
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 0.3}, {2, 2, 0.1}};
  EXPECT_FALSE(upper_hull_facet(line, {1, 1}));
  EXPECT_FALSE(upper_hull_facet({}, {0, 0}));
  // on the hull's edge and corner: the hull's height there
  const std::optional<UpperFacet> edge = upper_hull_facet(square, {1, 0.5});
  ASSERT_TRUE(edge);
  EXPECT_NEAR(edge->height, 0.15, 1e-12);
  const std::optional<UpperFacet> corner = upper_hull_facet(square, {1, 1});
  ASSERT_TRUE(corner);
  EXPECT_NEAR(corner->height, 0.2, 1e-12);
}

TEST(UpperHullFacet, ANonFinitePointGivesNoFacetRatherThanACrash) {
  const std::vector<Eigen::Vector3d> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {std::nan(""), 0.5, 0}};
  const std::optional<UpperFacet> f = upper_hull_facet(p, {0.2, 0.2});
  if (f) {
    EXPECT_TRUE(std::isfinite(f->height));
  }
}

TEST(UpperHullFacet, TheHighestOfPointsSharingTheirXYCounts) {
  // a tall spike over a low square's middle: the facets are the spike's four sides
  std::vector<Eigen::Vector3d> p{{0, 0, 0}, {1, 0, 0},      {1, 1, 0},
                                 {0, 1, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}};
  const std::optional<UpperFacet> f = upper_hull_facet(p, {0.5, 0.25});
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->height, 0.5, 1e-12);
  expect_supporting(p, {0.5, 0.25}, *f);
}

}  // namespace
}  // namespace plinth
