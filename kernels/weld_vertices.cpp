// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/weld_vertices.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace plinth {
namespace {

// pack three signed 21-bit cell coordinates into one key (cells wrap, which only costs a compare)
uint64_t cell_key(int64_t x, int64_t y, int64_t z) {
  const uint64_t mask = (uint64_t{1} << 21) - 1;
  return (static_cast<uint64_t>(x) & mask) | ((static_cast<uint64_t>(y) & mask) << 21) |
         ((static_cast<uint64_t>(z) & mask) << 42);
}

}  // namespace

WeldResult weld_vertices(const MatX3d& V, double tolerance) {
  const Eigen::Index n = V.rows();
  WeldResult out;
  out.old_to_new.assign(static_cast<size_t>(n), -1);
  std::vector<int32_t> kept;  // input index of each kept vertex
  kept.reserve(static_cast<size_t>(n));

  // exact welding: hash the coordinates' bits
  if (tolerance <= 0.0) {
    struct Hash {
      size_t operator()(const Eigen::Vector3d& p) const {
        size_t h = std::hash<double>()(p.x());
        h = h * 1000003u ^ std::hash<double>()(p.y());
        return h * 1000003u ^ std::hash<double>()(p.z());
      }
    };
    std::unordered_map<Eigen::Vector3d, int32_t, Hash> seen;
    seen.reserve(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      // a -0.0 and a 0.0 are the same point
      const Eigen::Vector3d p = V.row(i).transpose() + Eigen::Vector3d::Zero();
      auto [it, inserted] = seen.emplace(p, static_cast<int32_t>(kept.size()));
      if (inserted) {
        kept.push_back(static_cast<int32_t>(i));
      }
      out.old_to_new[static_cast<size_t>(i)] = it->second;
    }
  } else {
    // hash grid: cell -> head of a chain of kept vertices in that cell
    std::unordered_map<uint64_t, int32_t> head;
    head.reserve(static_cast<size_t>(n));
    std::vector<int32_t> next;  // chain link per kept vertex
    next.reserve(static_cast<size_t>(n));
    const double inv = 1.0 / tolerance;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d p = V.row(i).transpose();
      const int64_t cx = static_cast<int64_t>(std::floor(p.x() * inv));
      const int64_t cy = static_cast<int64_t>(std::floor(p.y() * inv));
      const int64_t cz = static_cast<int64_t>(std::floor(p.z() * inv));

      // find the earliest kept vertex within tolerance in the 27 cells around p
      int32_t match = -1;
      for (int64_t dx = -1; dx <= 1; ++dx) {
        for (int64_t dy = -1; dy <= 1; ++dy) {
          for (int64_t dz = -1; dz <= 1; ++dz) {
            auto it = head.find(cell_key(cx + dx, cy + dy, cz + dz));
            for (int32_t k = it == head.end() ? -1 : it->second; k >= 0; k = next[size_t(k)]) {
              const Eigen::Vector3d q = V.row(kept[size_t(k)]).transpose();
              if ((p - q).cwiseAbs().maxCoeff() <= tolerance && (match < 0 || k < match)) {
                match = k;
              }
            }
          }
        }
      }
      if (match >= 0) {
        out.old_to_new[static_cast<size_t>(i)] = match;
        continue;
      }

      // keep p as a new vertex at the head of its cell's chain
      const int32_t id = static_cast<int32_t>(kept.size());
      kept.push_back(static_cast<int32_t>(i));
      auto [it, inserted] = head.emplace(cell_key(cx, cy, cz), id);
      next.push_back(inserted ? -1 : it->second);
      it->second = id;
      out.old_to_new[static_cast<size_t>(i)] = id;
    }
  }

  // gather the kept positions
  out.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t k = 0; k < kept.size(); ++k) {
    out.V.row(static_cast<Eigen::Index>(k)) = V.row(kept[k]);
  }
  return out;
}

}  // namespace plinth
