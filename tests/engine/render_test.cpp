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

}  // namespace
}  // namespace plinth
