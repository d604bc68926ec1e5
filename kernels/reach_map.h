// SPDX-License-Identifier: GPL-3.0-or-later
// A reachability map of a serial arm: which hand poses, binned by position, approach direction
// and roll, some joint values within the limits put the tool at. Built by sampling the joint
// space in parallel until new samples stop finding new bins; a query is one bit lookup.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "kernels/arm_chain.h"

namespace plinth {

/// How fine a map is and how long it samples.
struct ReachMapOptions {
  double voxel = 0.05;      ///< edge of a position cell, metres
  int direction_cells = 3;  ///< cells along each cube-face edge: 6 n^2 approach directions
  /// Bins of the roll about the approach axis; 0: 1 when chain_rolls_freely, else 8.
  int rolls = 0;
  /// Sampling stops after a round of 2^20 joint samples of which fewer than this fraction
  /// found a bin not found before (the chance that a random joint configuration's pose is
  /// missing from the map) ...
  double missing = 2e-4;
  /// ... or after this many samples (0: no cap).
  uint64_t max_samples = 0;
};

/// The map: a bit per bin of a cube of position cells around the base origin (the arm's reach
/// bound on each side, of the key point below) times approach directions (the tool's z axis, on an
/// equal-angle cube map) times rolls (the tool's x axis about z). A set bit: some sampled joint
/// values put the tool in that bin. Plain data; poses are in the arm's base frame B.
struct ReachMap {
  double voxel = 0;
  int cells = 0;                                     ///< position cells per axis
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< the cube's lowest corner, in B
  /// The point binned for a tool pose: this far from the tool origin along -z of T (the wrist
  /// point chain_wrist_offset finds), so that the hand's offset along its approach does not
  /// couple position and direction.
  double key_offset = 0;
  int direction_cells = 0;
  int rolls = 0;
  uint64_t samples = 0;  ///< joint samples drawn to build it
  int rounds = 0;        ///< sampling rounds
  double missing = 1;    ///< the last round's share of samples that found a new bin
  std::vector<uint64_t> bits;

  /// Number of bins: cells^3 6 direction_cells^2 rolls.
  uint64_t bins() const;
  /// The bin of the tool pose X_BT; nullopt outside the cube (beyond reach).
  std::optional<uint64_t> bin(const Eigen::Isometry3d& X_BT) const;
  /// Whether the bin of X_BT was reached.
  bool reachable(const Eigen::Isometry3d& X_BT) const;
  /// Whether bin b was reached.
  bool reached(uint64_t b) const { return (bits[b >> 6] >> (b & 63)) & 1u; }
  /// Number of bins reached.
  uint64_t reached_bins() const;
  /// The bin's position cell (x, y, z indices), approach cell (face 0..5, u, v) and roll.
  struct Coordinates {
    int x, y, z, face, u, v, roll;
  };
  Coordinates coordinates(uint64_t b) const;
  /// The bin at those coordinates (each within its range).
  uint64_t bin_at(const Coordinates& c) const;
};

/// The map of `chain` (joint values drawn uniformly within its limits) with `options`, built on
/// the TBB pool. The same map, bit for bit, for any number of threads. Throws
/// std::invalid_argument on a voxel, direction_cells or rolls out of range, or a map over 2^34
/// bins.
ReachMap build_reach_map(const ArmChain& chain, const ReachMapOptions& options);

}  // namespace plinth
