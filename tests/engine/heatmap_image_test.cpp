// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/heatmap_image.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "tests/test_files.h"

namespace plinth {
namespace {

// a cube's heatmap on a plate with a hole, with full support (cells of three verdicts)
struct PlateMap {
  std::shared_ptr<const PlacementModel> env =
      load_placement_model("gen:plate_with_hole:size=0.5,hole=0.12");
  Heatmap map;
  PlateMap() {
    HeatmapOptions options;
    options.resolution = 0.02;
    options.place.full_support = true;
    options.place.clearance = false;
    map = compute_heatmap(load_placement_model("gen:cube:side=0.06"), env, options);
  }
};

const uint8_t* pixel(const Image& image, const Eigen::Vector2i& p) {
  return &image.bgr[(size_t(p.y()) * size_t(image.width) + size_t(p.x())) * 3];
}

// the verdict whose colour is nearest a pixel's
CellVerdict nearest_verdict(const uint8_t* px) {
  CellVerdict best = CellVerdict::kNone;
  double best_d = INFINITY;
  for (int v = 0; v < int(CellVerdict::kNoSurface); ++v) {
    const std::array<uint8_t, 3> c = verdict_colour(CellVerdict(v));
    const double d = std::hypot(px[0] - c[0], px[1] - c[1], px[2] - c[2]);
    if (d < best_d) {
      best_d = d;
      best = CellVerdict(v);
    }
  }
  return best;
}

// whether the legend strip holds a pixel of exactly this colour
bool legend_has(const Image& image, const HeatmapLayout& layout, const std::array<uint8_t, 3>& c) {
  for (int y = layout.legend_y; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* px = pixel(image, {x, y});
      if (px[0] == c[0] && px[1] == c[1] && px[2] == c[2]) {
        return true;
      }
    }
  }
  return false;
}

TEST(HeatmapImage, PicturesHaveTheRequestedSize) {
  const PlateMap plate;
  const HeatmapLayout square = heatmap_layout(plate.map.view, {600, 0});
  EXPECT_EQ(square.width, 600);
  EXPECT_EQ(square.map_width, 600);
  EXPECT_EQ(square.map_height, 600);  // the plate is square
  EXPECT_GT(square.height, 600);      // and the legend below it
  const HeatmapLayout wide = heatmap_layout(plate.map.view, {900, 500});
  EXPECT_EQ(wide.width, 900);
  EXPECT_EQ(wide.height, 500);
  EXPECT_LE(wide.map_height, wide.legend_y);
  const Image view = render_top_view(*plate.env, plate.map.view, wide);
  const Image value = value_image(plate.map, wide, view);
  const Image verdicts = verdict_image(plate.map, wide, view);
  // written and decoded: the size asked for
  for (const Image* image : {&value, &verdicts}) {
    const std::string path = (test::temp_dir() / "map.png").string();
    write_png(path, *image);
    const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(back.empty());
    EXPECT_EQ(back.cols, 900);
    EXPECT_EQ(back.rows, 500);
  }
  EXPECT_THROW(heatmap_layout(plate.map.view, {100, 0}), std::invalid_argument);
  EXPECT_THROW(heatmap_layout(plate.map.view, {800, 40}), std::invalid_argument);
}

TEST(HeatmapImage, EachCellShowsItsVerdictAndTheLegendTheVerdictsCounted) {
  const PlateMap plate;
  const HeatmapLayout layout = heatmap_layout(plate.map.view, {500, 0});
  const Image view = render_top_view(*plate.env, plate.map.view, layout);
  const Image image = verdict_image(plate.map, layout, view);
  for (int i = 0; i < plate.map.height; ++i) {
    for (int j = 0; j < plate.map.width; ++j) {
      const CellVerdict v = plate.map.verdict[size_t(i) * size_t(plate.map.width) + size_t(j)];
      const Eigen::Vector2i p = cell_pixel(plate.map, layout, i, j);
      if (v == CellVerdict::kNoSurface) {
        // clear: the view as it was
        EXPECT_EQ(std::vector<uint8_t>(pixel(image, p), pixel(image, p) + 3),
                  std::vector<uint8_t>(pixel(view, p), pixel(view, p) + 3));
      } else {
        EXPECT_EQ(nearest_verdict(pixel(image, p)), v) << i << " " << j;
      }
    }
  }
  // the legend: a swatch for each verdict counted, none for the others
  for (int v = 0; v < int(CellVerdict::kNoSurface); ++v) {
    EXPECT_EQ(legend_has(image, layout, verdict_colour(CellVerdict(v))),
              plate.map.counts[size_t(v)] > 0)
        << cell_verdict_name(CellVerdict(v));
  }
  EXPECT_GT(plate.map.counts[size_t(CellVerdict::kNone)], 0);
  EXPECT_GT(plate.map.counts[size_t(CellVerdict::kInclusion)], 0);
}

TEST(HeatmapImage, TheValueMapColoursPlacedCellsAndGreysTheOthers) {
  const PlateMap plate;
  const HeatmapLayout layout = heatmap_layout(plate.map.view, {500, 0});
  const Image view = render_top_view(*plate.env, plate.map.view, layout);
  const Image image = value_image(plate.map, layout, view);
  for (size_t k = 0; k < plate.map.verdict.size(); ++k) {
    const int i = int(k / size_t(plate.map.width)), j = int(k % size_t(plate.map.width));
    const Eigen::Vector2i p = cell_pixel(plate.map, layout, i, j);
    const uint8_t* a = pixel(image, p);
    const uint8_t* b = pixel(view, p);
    const bool same = a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
    EXPECT_EQ(same, plate.map.verdict[k] == CellVerdict::kNoSurface) << i << " " << j;
    if (plate.map.verdict[k] != CellVerdict::kNoSurface && std::isnan(plate.map.value[k])) {
      // greyed: blue, green and red alike
      EXPECT_LE(std::abs(int(a[0]) - int(a[2])), 12);
    }
  }
  // the plate's top is seen and shaded, the hole is not
  const Eigen::Vector2i centre =
      cell_pixel(plate.map, layout, plate.map.height / 2, plate.map.width / 2);
  EXPECT_EQ(pixel(view, centre)[0], 255);
  const Eigen::Vector2i on_plate = cell_pixel(plate.map, layout, 2, 2);
  EXPECT_LT(pixel(view, on_plate)[0], 255);
}

TEST(HeatmapImage, PointsAreMarkedInTheirVerdictsColoursTheHighestOnTop) {
  const auto shelf = load_placement_model("gen:shelf");
  const TopView view = top_view(*shelf, {0, 0, -1});
  const HeatmapLayout layout = heatmap_layout(view, {400, 0});
  const Image base = render_top_view(*shelf, view, layout);
  // two clicks one above the other (the higher one wins), one beside them
  const std::vector<Eigen::Vector3d> p_W = {{0.1, 0.15, 1.2}, {0.1, 0.15, 0.3}, {-0.2, 0.1, 0.6}};
  const std::vector<CellVerdict> verdicts = {CellVerdict::kNone, CellVerdict::kStability,
                                             CellVerdict::kCollision};
  const Image image = point_verdict_image(view, layout, base, p_W, verdicts, 0.04);
  const auto at = [&](const Eigen::Vector3d& p) {
    const int x = layout.map_x + int((p.x() - view.lo.x()) * layout.pixels_per_metre);
    const int y = layout.map_y + int((view.hi.y() - p.y()) * layout.pixels_per_metre);
    return nearest_verdict(pixel(image, {x, y}));
  };
  EXPECT_EQ(at(p_W[0]), CellVerdict::kNone);
  EXPECT_EQ(at(p_W[2]), CellVerdict::kCollision);
  // the legend lists all three
  for (const CellVerdict v : verdicts) {
    const std::array<uint8_t, 3> c = verdict_colour(v);
    EXPECT_TRUE(legend_has(image, layout, c)) << cell_verdict_name(v);
  }
  EXPECT_FALSE(legend_has(image, layout, verdict_colour(CellVerdict::kInclusion)));
}

}  // namespace
}  // namespace plinth
