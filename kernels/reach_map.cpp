// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/reach_map.h"

#include <atomic>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "kernels/parallel_for.h"

namespace plinth {
namespace {

constexpr int kChunkBits = 14;  // samples per chunk: 2^14, kOuter heads times kInner tails
constexpr int kInner = 64;
constexpr int kOuter = (1 << kChunkBits) / kInner;
constexpr int kRoundBits = 20;  // samples per round: 2^20

// splitmix64: a chunk's own stream, from its number alone
struct SplitMix {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
};

// the index of `x` in n equal cells of [0, 1), clamped into range
int cell(double x, int n) {
  const int k = int(std::floor(x * n));
  return k < 0 ? 0 : (k >= n ? n - 1 : k);
}

}  // namespace

uint64_t ReachMap::bins() const {
  return uint64_t(cells) * uint64_t(cells) * uint64_t(cells) * 6 * uint64_t(direction_cells) *
         uint64_t(direction_cells) * uint64_t(rolls);
}

std::optional<uint64_t> ReachMap::bin(const Eigen::Isometry3d& X_BT) const {
  // the key point's position cell
  const Eigen::Vector3d g =
      (X_BT.translation() - key_offset * X_BT.linear().col(2) - origin) / voxel;
  if (!(g.minCoeff() >= 0 && g.maxCoeff() < cells)) {
    return std::nullopt;
  }
  Coordinates c{};
  c.x = int(g.x());
  c.y = int(g.y());
  c.z = int(g.z());
  // the approach direction's cube face (its largest component and sign) and equal-angle cell
  const Eigen::Matrix3d R = X_BT.linear();
  const Eigen::Vector3d z = R.col(2);
  int m = 0;
  z.cwiseAbs().maxCoeff(&m);
  const int iu = (m + 1) % 3, iv = (m + 2) % 3;
  const double zm = std::abs(z(m));
  c.face = 2 * m + (z(m) < 0 ? 1 : 0);
  c.u = cell(std::atan2(z(iu), zm) / (M_PI / 2) + 0.5, direction_cells);
  c.v = cell(std::atan2(z(iv), zm) / (M_PI / 2) + 0.5, direction_cells);
  // the roll: the tool's x axis about z from the face's u axis (never along z on that face)
  if (rolls > 1) {
    const Eigen::Vector3d r = (Eigen::Vector3d::Unit(iu) - z(iu) * z).normalized();
    const Eigen::Vector3d w = z.cross(r);
    const Eigen::Vector3d x = R.col(0);
    c.roll = cell((std::atan2(x.dot(w), x.dot(r)) + M_PI) / (2 * M_PI), rolls);
  }
  return bin_at(c);
}

uint64_t ReachMap::bin_at(const Coordinates& c) const {
  const uint64_t n = uint64_t(cells), d = uint64_t(direction_cells);
  const uint64_t voxel_index = (uint64_t(c.x) * n + uint64_t(c.y)) * n + uint64_t(c.z);
  const uint64_t direction = (uint64_t(c.face) * d + uint64_t(c.u)) * d + uint64_t(c.v);
  return (voxel_index * 6 * d * d + direction) * uint64_t(rolls) + uint64_t(c.roll);
}

ReachMap::Coordinates ReachMap::coordinates(uint64_t b) const {
  const uint64_t n = uint64_t(cells), d = uint64_t(direction_cells);
  Coordinates c{};
  c.roll = int(b % uint64_t(rolls));
  b /= uint64_t(rolls);
  c.v = int(b % d);
  b /= d;
  c.u = int(b % d);
  b /= d;
  c.face = int(b % 6);
  b /= 6;
  c.z = int(b % n);
  b /= n;
  c.y = int(b % n);
  c.x = int(b / n);
  return c;
}

bool ReachMap::reachable(const Eigen::Isometry3d& X_BT) const {
  const std::optional<uint64_t> b = bin(X_BT);
  return b && reached(*b);
}

uint64_t ReachMap::reached_bins() const {
  uint64_t n = 0;
  for (uint64_t w : bits) {
    n += uint64_t(std::popcount(w));
  }
  return n;
}

ReachMap build_reach_map(const ArmChain& chain, const ReachMapOptions& options) {
  if (!(options.voxel > 0) || !std::isfinite(options.voxel)) {
    throw std::invalid_argument("reach map: the voxel must be a positive length");
  }
  if (options.direction_cells < 1 || options.direction_cells > 64) {
    throw std::invalid_argument("reach map: direction cells must be in 1..64");
  }
  if (options.rolls < 0 || options.rolls > 360) {
    throw std::invalid_argument("reach map: rolls must be in 0..360");
  }
  // the grid: a cube of cells around the base origin, the reach bound on each side
  ReachMap map;
  const double bound = chain_reach_bound(chain);
  map.voxel = options.voxel;
  map.cells = std::max(1, int(std::ceil(2 * bound / options.voxel)));
  map.origin = Eigen::Vector3d::Constant(-0.5 * map.cells * map.voxel);
  map.direction_cells = options.direction_cells;
  map.rolls = options.rolls > 0 ? options.rolls : (chain_rolls_freely(chain) ? 1 : 8);
  map.key_offset = chain_wrist_offset(chain);
  if (2 * bound / options.voxel > 1 << 16 || map.bins() > (uint64_t(1) << 34)) {
    throw std::invalid_argument("reach map: over 2^34 bins; choose a coarser voxel");
  }
  map.bits.assign(size_t((map.bins() + 63) / 64), 0);

  // the chain split after its first half of moving joints: each chunk draws kInner tail poses
  // and kOuter head poses and takes every product, two sample streams for the price of one
  const int dof = chain.dof();
  const int head_dof = (dof + 1) / 2;
  ArmChain head, tail;
  std::vector<double> lower, span;
  for (const ArmJoint& j : chain.joints) {
    (head.dof() < head_dof ? head : tail).joints.push_back(j);
    if (j.type != ArmJoint::Type::kFixed) {
      lower.push_back(j.lower);
      span.push_back(j.upper - j.lower);
    }
  }

  // rounds of chunks of samples, each chunk its own stream; a bit is set by an atomic OR, so
  // the map after a round is the same whatever ran where
  constexpr uint64_t kChunks = uint64_t(1) << (kRoundBits - kChunkBits);
  while (true) {
    const uint64_t round = uint64_t(map.rounds);
    std::atomic<uint64_t> fresh{0};
    parallel_for_ranges(uint64_t(0), uint64_t(kChunks), uint64_t(1), [&](const auto& range) {
      std::vector<double> q(static_cast<size_t>(dof));
      std::vector<Eigen::Isometry3d> X_HT(kInner);
      for (uint64_t chunk = range.begin(); chunk != range.end(); ++chunk) {
        SplitMix rng{(round * kChunks + chunk) * 0x2545f4914f6cdd1dull};
        const auto draw = [&](int from, int to) {
          for (int k = from; k < to; ++k) {
            q[size_t(k)] = lower[size_t(k)] + rng.uniform() * span[size_t(k)];
          }
        };
        // the tail's poses in the head's last frame H
        for (Eigen::Isometry3d& X : X_HT) {
          draw(head_dof, dof);
          X = chain_forward(tail, q.data() + head_dof);
        }
        uint64_t set = 0;
        for (int o = 0; o < kOuter; ++o) {
          draw(0, head_dof);
          const Eigen::Isometry3d X_BH = chain_forward(head, q.data());
          for (const Eigen::Isometry3d& X : X_HT) {
            const std::optional<uint64_t> b = map.bin(X_BH * X);
            if (!b) {
              continue;
            }
            const uint64_t bit = uint64_t(1) << (*b & 63);
            std::atomic_ref<uint64_t> word(map.bits[size_t(*b >> 6)]);
            if ((word.load(std::memory_order_relaxed) & bit) == 0 &&
                (word.fetch_or(bit, std::memory_order_relaxed) & bit) == 0) {
              ++set;
            }
          }
        }
        fresh += set;
      }
    });
    ++map.rounds;
    map.samples += uint64_t(1) << kRoundBits;
    // stop when a sample of the last round found a new bin with less than the chance asked for
    // (the Good-Turing estimate of the joint space's share that lands outside the map), or at
    // the cap
    map.missing = double(fresh) / double(uint64_t(1) << kRoundBits);
    if ((map.rounds >= 2 && map.missing < options.missing) ||
        (options.max_samples > 0 && map.samples >= options.max_samples)) {
      break;
    }
  }
  return map;
}

}  // namespace plinth
