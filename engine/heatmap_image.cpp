// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/heatmap_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "kernels/parallel_for.h"

namespace plinth {
namespace {

constexpr int kItemWidth = 128;  // a legend item's width, pixels
constexpr int kRowHeight = 20;   // a legend row's
constexpr int kScaleRow = 34;    // the scale bar's row
constexpr double kBlend = 0.7;   // a cell's colour over the view
constexpr double kFont = 0.4;    // Hershey simplex scale
const cv::Scalar kInk(40, 40, 40);

// legend rows for `items` items across `width` pixels
int legend_rows(int items, int width) {
  const int per_row = std::max(1, (width - 16) / kItemWidth);
  return (items + per_row - 1) / per_row;
}

// a picture's pixels as an OpenCV matrix (shared, not copied)
cv::Mat as_mat(Image& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, image.bgr.data());
}

// blend `colour` over the pixels of cell k
void blend_cell(Image& image, const Heatmap& map, const HeatmapLayout& layout, size_t k,
                const std::array<uint8_t, 3>& colour, double alpha) {
  const int i = int(k / size_t(map.width)), j = int(k % size_t(map.width));
  const double s = layout.pixels_per_metre * map.resolution;
  // rows go down the picture as the view's y goes up
  const int x0 = layout.map_x + int(std::lround(j * s));
  const int x1 = layout.map_x + int(std::lround((j + 1) * s));
  const int y0 = layout.map_y + layout.map_height - int(std::lround((i + 1) * s));
  const int y1 = layout.map_y + layout.map_height - int(std::lround(i * s));
  for (int y = std::max(y0, 0); y < std::min(y1, image.height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x1, image.width); ++x) {
      uint8_t* px = &image.bgr[(size_t(y) * size_t(image.width) + size_t(x)) * 3];
      for (int c = 0; c < 3; ++c) {
        px[c] = uint8_t(std::lround((1 - alpha) * px[c] + alpha * colour[size_t(c)]));
      }
    }
  }
}

// the legend's white strip
void clear_legend(Image& image, const HeatmapLayout& layout) {
  cv::Mat mat = as_mat(image);
  cv::rectangle(mat, cv::Point(0, layout.legend_y), cv::Point(image.width, image.height),
                cv::Scalar(255, 255, 255), cv::FILLED);
}

// a scale bar of a round length, about a quarter of the map's width, at the legend's last row
void draw_scale_bar(Image& image, const HeatmapLayout& layout) {
  cv::Mat mat = as_mat(image);
  const double target = 0.25 * layout.map_width / layout.pixels_per_metre;
  const double base = std::pow(10.0, std::floor(std::log10(target)));
  double length = base;
  for (const double step : {2.0, 5.0}) {
    if (base * step <= target) {
      length = base * step;
    }
  }
  const int bar = std::max(1, int(std::lround(length * layout.pixels_per_metre)));
  const int y = image.height - 12, x0 = 10;
  cv::line(mat, {x0, y}, {x0 + bar, y}, kInk, 2);
  cv::line(mat, {x0, y - 5}, {x0, y + 1}, kInk, 1);
  cv::line(mat, {x0 + bar, y - 5}, {x0 + bar, y + 1}, kInk, 1);
  char label[32];
  std::snprintf(label, sizeof label, "%g m", length);
  cv::putText(mat, label, {x0 + bar + 8, y + 4}, cv::FONT_HERSHEY_SIMPLEX, kFont, kInk, 1,
              cv::LINE_AA);
}

// a legend item: a swatch and its text, at item slot `slot`
void draw_item(Image& image, const HeatmapLayout& layout, int slot, const cv::Scalar& colour,
               bool outline_only, const std::string& text) {
  cv::Mat mat = as_mat(image);
  const int per_row = std::max(1, (image.width - 16) / kItemWidth);
  const int x = 10 + (slot % per_row) * kItemWidth;
  const int y = layout.legend_y + 6 + (slot / per_row) * kRowHeight;
  cv::rectangle(mat, cv::Point(x, y), cv::Point(x + 12, y + 12), colour,
                outline_only ? 1 : cv::FILLED);
  if (outline_only) {
    cv::rectangle(mat, cv::Point(x, y), cv::Point(x + 12, y + 12), kInk, 1);
  }
  cv::putText(mat, text, {x + 18, y + 11}, cv::FONT_HERSHEY_SIMPLEX, kFont, kInk, 1, cv::LINE_AA);
}

// the legend of verdicts: each present with its count, and the scale
void draw_verdict_legend(Image& image, const HeatmapLayout& layout,
                         const std::array<int64_t, kCellVerdicts>& counts) {
  clear_legend(image, layout);
  int slot = 0;
  for (int v = 0; v < kCellVerdicts; ++v) {
    const int64_t n = counts[size_t(v)];
    if (n == 0) {
      continue;
    }
    const std::array<uint8_t, 3> c = verdict_colour(CellVerdict(v));
    std::string name = cell_verdict_name(CellVerdict(v));
    std::replace(name.begin(), name.end(), '_', ' ');
    draw_item(image, layout, slot++, cv::Scalar(c[0], c[1], c[2]),
              CellVerdict(v) == CellVerdict::kNoSurface, name + " " + std::to_string(n));
  }
  draw_scale_bar(image, layout);
}

}  // namespace

HeatmapLayout heatmap_layout(const TopView& view, const HeatmapImageOptions& options) {
  if (options.width < 160) {
    throw std::invalid_argument("a heatmap picture must be at least 160 pixels wide");
  }
  HeatmapLayout layout;
  layout.width = options.width;
  const int legend = kRowHeight * legend_rows(kCellVerdicts, options.width) + kScaleRow;
  const Eigen::Vector2d extent = view.hi - view.lo;
  // the map fitted into the picture above the legend, square pixels, centred
  if (options.height == 0) {
    layout.pixels_per_metre = options.width / extent.x();
    layout.height =
        std::min(16384, int(std::lround(extent.y() * layout.pixels_per_metre)) + legend);
  } else {
    layout.height = options.height;
    if (options.height < legend + 16) {
      throw std::invalid_argument("a heatmap picture this wide must be at least " +
                                  std::to_string(legend + 16) + " pixels high");
    }
  }
  const int room = layout.height - legend;
  layout.pixels_per_metre = std::min(options.width / extent.x(), room / extent.y());
  layout.map_width = std::max(1, int(std::lround(extent.x() * layout.pixels_per_metre)));
  layout.map_height = std::max(1, int(std::lround(extent.y() * layout.pixels_per_metre)));
  layout.map_x = (options.width - layout.map_width) / 2;
  layout.map_y = (room - layout.map_height) / 2;
  layout.legend_y = room;
  return layout;
}

Eigen::Vector2i cell_pixel(const Heatmap& map, const HeatmapLayout& layout, int i, int j) {
  const double s = layout.pixels_per_metre * map.resolution;
  return {layout.map_x + int(std::floor((j + 0.5) * s)),
          layout.map_y + layout.map_height - 1 - int(std::floor((i + 0.5) * s))};
}

Image render_top_view(const PlacementModel& env, const TopView& view, const HeatmapLayout& layout) {
  Image image;
  image.width = layout.width;
  image.height = layout.height;
  image.bgr.assign(size_t(image.width) * size_t(image.height) * 3, 255);
  // each map pixel's surface: its height (NaN for none) and shade
  const size_t n = size_t(layout.map_width) * size_t(layout.map_height);
  std::vector<double> height(n, std::nan("")), shade(n, 0);
  std::vector<uint8_t> below(n, 0);
  const Eigen::Vector3d light = (0.8 * view.up_W - 0.3 * view.e1_W + 0.5 * view.e2_W).normalized();
  parallel_for(0, layout.map_height, [&](int y) {
    for (int x = 0; x < layout.map_width; ++x) {
      const double u = view.lo.x() + (x + 0.5) / layout.pixels_per_metre;
      const double v = view.hi.y() - (y + 0.5) / layout.pixels_per_metre;
      const ViewHit hit = view_hit(env, view, u, v);
      if (hit.face < 0) {
        continue;
      }
      const size_t k = size_t(y) * size_t(layout.map_width) + size_t(x);
      height[k] = hit.p_W.dot(view.up_W);
      shade[k] = 0.45 + 0.55 * std::max(0.0, hit.n_W.dot(light));
      below[k] = height[k] < view.floor ? 1 : 0;
    }
  });
  // the heights seen, for the tint
  double lo = INFINITY, hi = -INFINITY;
  for (const double h : height) {
    if (std::isfinite(h)) {
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  }
  const double span = hi > lo ? hi - lo : 1.0;
  // each pixel: a warm grey by shade and height, darker where the height jumps, dim below a level
  parallel_for(0, layout.map_height, [&](int y) {
    for (int x = 0; x < layout.map_width; ++x) {
      const size_t k = size_t(y) * size_t(layout.map_width) + size_t(x);
      if (!std::isfinite(height[k])) {
        continue;
      }
      double f = shade[k] * (0.7 + 0.3 * (height[k] - lo) / span);
      const auto jump = [&](size_t other) {
        return !std::isfinite(height[other]) || std::abs(height[other] - height[k]) > 0.01;
      };
      if ((x + 1 < layout.map_width && jump(k + 1)) ||
          (y + 1 < layout.map_height && jump(k + size_t(layout.map_width)))) {
        f *= 0.6;
      }
      if (below[k]) {
        f *= 0.55;
      }
      uint8_t* px =
          &image.bgr[(size_t(layout.map_y + y) * size_t(image.width) + size_t(layout.map_x + x)) *
                     3];
      const double base[3] = {200, 212, 222};  // B, G, R
      for (int c = 0; c < 3; ++c) {
        px[c] = uint8_t(std::lround(std::clamp(base[c] * f, 0.0, 255.0)));
      }
    }
  });
  return image;
}

std::array<uint8_t, 3> verdict_colour(CellVerdict v) {
  switch (v) {
    case CellVerdict::kNone:
      return {80, 175, 76};  // green
    case CellVerdict::kInclusion:
      return {0, 152, 255};  // orange
    case CellVerdict::kStability:
      return {54, 67, 244};  // red
    case CellVerdict::kReach:
      return {176, 39, 156};  // purple
    case CellVerdict::kCollision:
      return {243, 150, 33};  // blue
    default:
      return {255, 255, 255};
  }
}

Image value_image(const Heatmap& map, const HeatmapLayout& layout, const Image& view) {
  Image image = view;
  // the value's range: 0 to the largest
  double top = 0;
  for (const double v : map.value) {
    if (std::isfinite(v)) {
      top = std::max(top, v);
    }
  }
  const double scale = top > 0 ? 255.0 / top : 0.0;
  // viridis of each value, OpenCV's colormap on 8-bit levels
  cv::Mat levels(1, 256, CV_8UC1), colours;
  for (int k = 0; k < 256; ++k) {
    levels.at<uint8_t>(0, k) = uint8_t(k);
  }
  cv::applyColorMap(levels, colours, cv::COLORMAP_VIRIDIS);
  const auto colour_of = [&](double v) {
    const cv::Vec3b c =
        colours.at<cv::Vec3b>(0, int(std::lround(std::clamp(v * scale, 0.0, 255.0))));
    return std::array<uint8_t, 3>{c[0], c[1], c[2]};
  };
  for (size_t k = 0; k < map.value.size(); ++k) {
    if (std::isfinite(map.value[k])) {
      blend_cell(image, map, layout, k, colour_of(map.value[k]), kBlend);
    } else if (map.verdict[k] != CellVerdict::kNoSurface) {
      blend_cell(image, map, layout, k, {70, 70, 70}, 0.55);
    }
  }
  // the legend: the colour bar with its range, the cells without placement, the scale
  clear_legend(image, layout);
  cv::Mat mat = as_mat(image);
  const int bar_x = 10, bar_y = layout.legend_y + 6, bar_w = std::min(200, image.width / 3);
  for (int x = 0; x < bar_w; ++x) {
    const cv::Vec3b c = colours.at<cv::Vec3b>(0, x * 255 / std::max(1, bar_w - 1));
    cv::line(mat, {bar_x + x, bar_y}, {bar_x + x, bar_y + 12}, cv::Scalar(c[0], c[1], c[2]));
  }
  char range[64];
  if (map.value_kind == HeatmapValue::kMargin) {
    std::snprintf(range, sizeof range, "margin 0 - %.1f mm", top * 1e3);
  } else {
    std::snprintf(range, sizeof range, "poses 0 - %.0f", top);
  }
  cv::putText(mat, range, {bar_x + bar_w + 8, bar_y + 11}, cv::FONT_HERSHEY_SIMPLEX, kFont, kInk, 1,
              cv::LINE_AA);
  const int none_x = bar_x + bar_w + 8 + 150;
  if (none_x + 120 < image.width) {
    cv::rectangle(mat, cv::Point(none_x, bar_y), cv::Point(none_x + 12, bar_y + 12),
                  cv::Scalar(70, 70, 70), cv::FILLED);
    cv::putText(mat, "no placement", {none_x + 18, bar_y + 11}, cv::FONT_HERSHEY_SIMPLEX, kFont,
                kInk, 1, cv::LINE_AA);
  }
  draw_scale_bar(image, layout);
  return image;
}

Image verdict_image(const Heatmap& map, const HeatmapLayout& layout, const Image& view) {
  Image image = view;
  for (size_t k = 0; k < map.verdict.size(); ++k) {
    if (map.verdict[k] != CellVerdict::kNoSurface) {
      blend_cell(image, map, layout, k, verdict_colour(map.verdict[k]), kBlend);
    }
  }
  draw_verdict_legend(image, layout, map.counts);
  return image;
}

Image point_verdict_image(const TopView& view, const HeatmapLayout& layout, const Image& base,
                          const std::vector<Eigen::Vector3d>& p_W,
                          const std::vector<CellVerdict>& verdicts, double mark) {
  Image image = base;
  // lowest first, each a square in its verdict's colour blended over the view (a higher one
  // replaces a lower one where they overlap)
  std::vector<size_t> order(p_W.size());
  for (size_t k = 0; k < order.size(); ++k) {
    order[k] = k;
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return p_W[a].dot(view.up_W) < p_W[b].dot(view.up_W);
  });
  const int half = std::max(2, int(std::lround(0.5 * mark * layout.pixels_per_metre)));
  std::array<int64_t, kCellVerdicts> counts{};
  for (const size_t k : order) {
    ++counts[size_t(verdicts[k])];
    const double u = p_W[k].dot(view.e1_W), v = p_W[k].dot(view.e2_W);
    const int x = layout.map_x + int(std::floor((u - view.lo.x()) * layout.pixels_per_metre));
    const int y = layout.map_y + int(std::floor((view.hi.y() - v) * layout.pixels_per_metre));
    const std::array<uint8_t, 3> c = verdict_colour(verdicts[k]);
    for (int py = std::max(y - half, 0); py < std::min(y + half, layout.legend_y); ++py) {
      for (int px = std::max(x - half, 0); px < std::min(x + half, image.width); ++px) {
        uint8_t* p = &image.bgr[(size_t(py) * size_t(image.width) + size_t(px)) * 3];
        for (int ch = 0; ch < 3; ++ch) {
          p[ch] = uint8_t(
              std::lround((1 - kBlend) * base.bgr[size_t(p - image.bgr.data()) + size_t(ch)] +
                          kBlend * c[size_t(ch)]));
        }
      }
    }
  }
  draw_verdict_legend(image, layout, counts);
  return image;
}

}  // namespace plinth
