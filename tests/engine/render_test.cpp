// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/render.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <set>

#include "engine/clusters.h"
#include "engine/error.h"
#include "engine/model.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

// the distinct non-white colours of an image
std::set<uint32_t> colours(const Image& im) {
  std::set<uint32_t> out;
  for (size_t p = 0; p < im.bgr.size(); p += 3) {
    const uint32_t c = im.bgr[p] | (im.bgr[p + 1] << 8) | (im.bgr[p + 2] << 16);
    if (c != 0xffffff) {
      out.insert(c);
    }
  }
  return out;
}

TEST(Render, CubeFromACornerShowsThreeClustersInThreeColours) {
  const Model m = load_model("gen:cube");
  const ClusteredModel c = cluster_model(m.mesh);
  RenderOptions o;
  o.width = 120;
  o.height = 90;
  const Image im = render_clusters(m.mesh, c.face_cluster, o);
  ASSERT_EQ(im.bgr.size(), size_t(120 * 90 * 3));
  // top and two sides, each flat and one cluster: exactly three colours
  EXPECT_EQ(colours(im).size(), 3u);
  // the corner is in the middle: the centre pixel is the model, the corners background
  EXPECT_NE(im.bgr[(45 * 120 + 60) * 3], 255);
  EXPECT_EQ(im.bgr[0], 255);
}

TEST(Render, PngDecodesWithTheRequestedSize) {
  const Model m = load_model("gen:table");
  const ClusteredModel c = cluster_model(m.mesh);
  RenderOptions o;
  o.width = 200;
  o.height = 150;
  const std::string path = (test::temp_dir() / "table.png").string();
  write_png(path, render_clusters(m.mesh, c.face_cluster, o));
  const cv::Mat back = cv::imread(path);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 200);
  EXPECT_EQ(back.rows, 150);
  EXPECT_THROW(write_png((test::temp_dir() / "no/such/dir/x.png").string(),
                         render_clusters(m.mesh, c.face_cluster, o)),
               InputError);
}

TEST(Render, APlacementShowsTheObjectInItsColourOnTheGreyEnvironment) {
  const Model table = load_model("gen:table");
  const Model cube = load_model("gen:cube");  // side 0.1, centred on its frame
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.2, 0.1, 0.8);  // resting on the top (z = 0.75)
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  const Image im = render_placement(table.mesh, cube.mesh, {X_WO}, o);
  // the view is fitted to the cube: its colour at the centre, and the table's grey around it
  const uint8_t* centre = &im.bgr[(60 * 160 + 80) * 3];
  EXPECT_FALSE(centre[0] == centre[1] && centre[1] == centre[2]);
  int64_t grey = 0, coloured = 0;
  for (size_t p = 0; p < im.bgr.size(); p += 3) {
    const bool is_grey = im.bgr[p] == im.bgr[p + 1] && im.bgr[p + 1] == im.bgr[p + 2];
    grey += is_grey && im.bgr[p] != 255 ? 1 : 0;
    coloured += is_grey ? 0 : 1;
  }
  EXPECT_GT(grey, 160 * 120 / 10);
  EXPECT_GT(coloured, 160 * 120 / 40);
  EXPECT_LT(coloured, 160 * 120 / 2);
  // two poses: a second colour
  Eigen::Isometry3d X_WO2 = X_WO;
  X_WO2.translation().x() -= 0.15;
  EXPECT_GT(colours(render_placement(table.mesh, cube.mesh, {X_WO, X_WO2}, o)).size(),
            colours(im).size());
}

}  // namespace
}  // namespace plinth
