// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/convex_decomposition.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "engine/model.h"
#include "kernels/convex_hull_3d.h"
#include "kernels/face_adjacency.h"

namespace plinth {
namespace {

ConvexDecomposition decompose(const Mesh& mesh, const ConvexDecompositionOptions& o = {}) {
  return convex_decomposition(
      mesh.V, mesh.F, face_components(face_adjacency(mesh.F, mesh.V.rows()), mesh.F.rows()), o);
}

// whether p lies inside the hull of the points P (by more than 1e-9)
bool inside_hull(const MatX3d& P, const Eigen::Vector3d& p) {
  const MatX3i H = convex_hull_3d(P);
  if (H.rows() == 0) {
    return false;
  }
  for (Eigen::Index h = 0; h < H.rows(); ++h) {
    const Eigen::Vector3d a = P.row(H(h, 0)), b = P.row(H(h, 1)), c = P.row(H(h, 2));
    if ((b - a).cross(c - a).normalized().dot(p - a) > -1e-9) {
      return false;
    }
  }
  return true;
}

bool inside_any_piece(const std::vector<MatX3d>& pieces, const Eigen::Vector3d& p) {
  for (const MatX3d& P : pieces) {
    if (inside_hull(P, p)) {
      return true;
    }
  }
  return false;
}

TEST(ConvexDecomposition, AConvexComponentIsOnePiece) {
  const Mesh cube = load_model("gen:cube").mesh;
  const ConvexDecomposition d = decompose(cube);
  EXPECT_EQ(d.num_pieces, 1);
  const std::vector<MatX3d> pieces = piece_points(cube.V, cube.F, d);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].rows(), 8);
}

TEST(ConvexDecomposition, TwoCubesApartAreTwoPiecesInComponentOrder) {
  const Mesh cube = load_model("gen:cube").mesh;
  Mesh two;
  two.V.resize(2 * cube.V.rows(), 3);
  two.V << cube.V, (cube.V.rowwise() + Eigen::RowVector3d(1, 0, 0));
  two.F.resize(2 * cube.F.rows(), 3);
  two.F << cube.F, (cube.F.array() + int32_t(cube.V.rows())).matrix();
  const std::vector<MatX3d> pieces = piece_points(two.V, two.F, decompose(two));
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_NEAR(pieces[0].col(0).maxCoeff(), 0.05, 1e-12);
  EXPECT_NEAR(pieces[1].col(0).minCoeff(), 0.95, 1e-12);
}

// the hull of a table would fill the space under its top; its pieces leave it free
TEST(ConvexDecomposition, ATableIsSplitSoTheSpaceUnderItsTopStaysFree) {
  const Mesh table = load_model("gen:table").mesh;  // 1.2 x 0.8, 0.75 high, one solid
  const ConvexDecomposition d = decompose(table);
  EXPECT_GE(d.num_pieces, 5);
  const std::vector<MatX3d> pieces = piece_points(table.V, table.F, d);
  ASSERT_EQ(int32_t(pieces.size()), d.num_pieces);
  // the middle under the top, and a point beside a leg, are in no piece
  EXPECT_FALSE(inside_any_piece(pieces, Eigen::Vector3d(0, 0, 0.3)));
  EXPECT_FALSE(inside_any_piece(pieces, Eigen::Vector3d(0.4, 0.2, 0.65)));
  // the top's middle and a leg's middle are in one
  EXPECT_TRUE(inside_any_piece(pieces, Eigen::Vector3d(0, 0, 0.73)));
  EXPECT_TRUE(inside_any_piece(pieces, Eigen::Vector3d(0.525, 0.325, 0.3)));
}

// the cup of a mug stays open, so an object can sit in it (or the referee sees it fall in)
TEST(ConvexDecomposition, AMugsCupIsNotFilled) {
  const Mesh mug = load_model("gen:mug").mesh;
  ConvexDecompositionOptions o;
  o.concavity = 0.002;
  const std::vector<MatX3d> pieces = piece_points(mug.V, mug.F, decompose(mug, o));
  EXPECT_GE(pieces.size(), 4u);
  EXPECT_FALSE(inside_any_piece(pieces, Eigen::Vector3d(0, 0, 0.06)));
  EXPECT_FALSE(inside_any_piece(pieces, Eigen::Vector3d(0, 0, 0.02)));
}

TEST(ConvexDecomposition, SameOnOneAndTwoThreads) {
  const Mesh shelf = load_model("gen:shelf").mesh;
  ConvexDecomposition one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = decompose(shelf);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = decompose(shelf);
  }
  EXPECT_EQ(one.num_pieces, two.num_pieces);
  EXPECT_EQ(one.face_piece, two.face_piece);
  EXPECT_GE(one.num_pieces, 2);
}

}  // namespace
}  // namespace plinth
