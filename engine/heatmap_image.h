// SPDX-License-Identifier: GPL-3.0-or-later
// Pictures of heatmaps: the environment seen from above (ray-traced with Embree through the
// heatmap's view), the cells coloured over it with OpenCV, a legend and a scale bar in metres.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "engine/heatmap.h"
#include "engine/render.h"

namespace plinth {

/// The size of a heatmap's pictures: `width` pixels wide, and `height` high (0: the map's own
/// aspect, plus the legend below it). The map is fitted into the part above the legend.
struct HeatmapImageOptions {
  int width = 800;
  int height = 0;
};

/// Where a heatmap's map lies in its pictures: pixels_per_metre, the map's top-left pixel and
/// size, and the legend's first row.
struct HeatmapLayout {
  int width = 0, height = 0;  ///< the picture's
  int map_x = 0, map_y = 0, map_width = 0, map_height = 0;
  double pixels_per_metre = 0;
  int legend_y = 0;
};

/// The layout of pictures of `view`'s extent at `options`' size; std::invalid_argument when the
/// size is too small for a map and its legend (under 160 pixels wide or under the legend's
/// height).
HeatmapLayout heatmap_layout(const TopView& view, const HeatmapImageOptions& options);

/// The pixel (column, row) at the centre of cell (i, j) of `map` in its pictures.
Eigen::Vector2i cell_pixel(const Heatmap& map, const HeatmapLayout& layout, int i, int j);

/// The environment as `view` sees it, over the map's part of the picture: each surface shaded
/// by its slope to a light from above and by its height, outlines where the height jumps, what
/// lies under a level's view dimmed, white where there is nothing.
Image render_top_view(const PlacementModel& env, const TopView& view, const HeatmapLayout& layout);

/// Points of `view` (a sweep's clicks, p_W: #P points in W) marked over `base` (a
/// render_top_view picture) in their verdicts' colours blended 70% over it, as squares of
/// side `mark` metres (at least 4 pixels), the lowest first so that the surfaces seen from above come out on top; a
/// legend of the verdicts with their counts and a scale bar.
Image point_verdict_image(const TopView& view, const HeatmapLayout& layout, const Image& base,
                          const std::vector<Eigen::Vector3d>& p_W,
                          const std::vector<CellVerdict>& verdicts, double mark);

/// The colour a verdict's cells take (B, G, R; a cell is that colour blended 70% over the
/// view), and its legend swatch's. No surface: white (its cells are left clear).
std::array<uint8_t, 3> verdict_colour(CellVerdict v);

/// The value map over `view` (a render_top_view picture): each cell with a placement coloured
/// by its value (OpenCV's viridis, 0 to the largest value), the cells where nothing holds
/// greyed, the cells without a surface clear; a colour bar with its range and a scale bar.
Image value_image(const Heatmap& map, const HeatmapLayout& layout, const Image& view);

/// The map of the test that rejected each cell over `view`: each verdict in its colour, the
/// cells without a surface clear; a legend of the verdicts present with their cell counts
/// (map.counts) and a scale bar.
Image verdict_image(const Heatmap& map, const HeatmapLayout& layout, const Image& view);

}  // namespace plinth
