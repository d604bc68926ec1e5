// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/planar_clusters.h"

#include <emmintrin.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include "kernels/parallel_for.h"
#include "kernels/radix_queue.h"
#include "kernels/spatial_partition.h"
#include "kernels/union_find.h"

namespace plinth {
namespace {

// a symmetric 3x3 matrix by its upper triangle
struct Sym3 {
  double xx, xy, xz, yy, yz, zz;

  Sym3& operator+=(const Sym3& o) {
    xx += o.xx;
    xy += o.xy;
    xz += o.xz;
    yy += o.yy;
    yz += o.yz;
    zz += o.zz;
    return *this;
  }
  friend Sym3 operator+(Sym3 a, const Sym3& b) { return a += b; }
};

// what a cluster carries: exact moments, and conservative bounds for the planarity tests
// (no default values: every field is set from its first face, in parallel). Three cache lines,
// the moments (all a queue key reads) in the first two; the centroid is not kept but worked out
// from the moments (centroid_of), as the plane fit does
struct alignas(64) Cluster {
  double area;
  Eigen::Vector3d m1;  // ∫ p dA
  Sym3 m2;             // ∫ p pᵀ dA
  Eigen::Vector3d ns;  // Σ A_f n_f
  Eigen::Vector3d normal;
  double lo, hi;  // normal·(p - centroid) over the vertices lies in [lo, hi]
  double radius;  // |p - centroid| <= radius over the vertices
  // face normals lie within angle h of the normal, kept as cos h and sin h (no trigonometry)
  double cos_h, sin_h;
  int32_t head, tail;  // the slots of its first and last members, linked through member_next
  bool has_normals;    // false: no face with a normal yet
};
static_assert(sizeof(Cluster) == 192);

// a cluster's centroid, ∫ p dA / area (zero without area), as moments_of finds it
Eigen::Vector3d centroid_of(const Cluster& X) {
  return X.area > 0 ? Eigen::Vector3d(X.m1 * (1.0 / X.area)) : Eigen::Vector3d::Zero();
}

// summed area moments about their centroid: what a merge's queue key and its plane fit need
struct Moments {
  double area;
  Eigen::Vector3d centroid;  // ∫ p dA / area (zero without area)
  Sym3 C;                    // covariance about the centroid, ∫ (p - c)(p - c)ᵀ dA / area
  Eigen::Vector3d ns;        // Σ A_f n_f
  double t, q, d;            // C's invariants: trace, sum of principal 2x2 minors, determinant
};

// the moments of area, ∫ p dA, ∫ p pᵀ dA and Σ A_f n_f about their centroid, with the
// covariance's invariants: the body of moments_of and merged_moments, inlined into each
[[gnu::always_inline]] inline Moments moments_inline(double area, const Eigen::Vector3d& m1,
                                                     const Sym3& m2, const Eigen::Vector3d& ns) {
  Moments M;
  M.area = area;
  M.ns = ns;
  if (area <= 0) {
    M.centroid.setZero();
    M.C = {0, 0, 0, 0, 0, 0};
    M.t = M.q = M.d = 0;
    return M;
  }
  const double inv_area = 1.0 / area;
  M.centroid = m1 * inv_area;
  const Eigen::Vector3d& c = M.centroid;
  Sym3& C = M.C;
  C.xx = m2.xx * inv_area - c.x() * c.x();
  C.xy = m2.xy * inv_area - c.x() * c.y();
  C.xz = m2.xz * inv_area - c.x() * c.z();
  C.yy = m2.yy * inv_area - c.y() * c.y();
  C.yz = m2.yz * inv_area - c.y() * c.z();
  C.zz = m2.zz * inv_area - c.z() * c.z();
  M.t = C.xx + C.yy + C.zz;
  M.q = C.xx * C.yy - C.xy * C.xy + C.xx * C.zz - C.xz * C.xz + C.yy * C.zz - C.yz * C.yz;
  // (cofactors along the first row)
  M.d = C.xx * (C.yy * C.zz - C.yz * C.yz) - C.xy * (C.xy * C.zz - C.yz * C.xz) +
        C.xz * (C.xy * C.yz - C.yy * C.xz);
  return M;
}

// the moments of area, ∫ p dA, ∫ p pᵀ dA and Σ A_f n_f about their centroid
Moments moments_of(double area, const Eigen::Vector3d& m1, const Sym3& m2,
                   const Eigen::Vector3d& ns) {
  return moments_inline(area, m1, m2, ns);
}

// the moments of clusters A and B merged
Moments merged_moments(const Cluster& A, const Cluster& B) {
  return moments_inline(A.area + B.area, A.m1 + B.m1, A.m2 + B.m2, A.ns + B.ns);
}

// the smallest eigenvalue of a covariance, from below: Newton on the characteristic cubic from
// any x0 at or below it rises monotonically to it (the cubic is convex and decreasing left of
// its smallest root), so every iterate is a lower bound; at most `steps` steps, fewer once a
// step makes no progress
double smallest_eigenvalue_from_below(const Moments& M, double x0, int steps) {
  double x = x0;
  for (int i = 0; i < steps; ++i) {
    const double p = ((-x + M.t) * x - M.q) * x + M.d;  // det(C - x I)
    const double dp = (-3 * x + 2 * M.t) * x - M.q;
    if (p <= 0 || dp >= 0) {
      break;  // at (or, numerically, past) the root
    }
    const double next = x - p / dp;
    if (!(next > x)) {
      break;
    }
    x = next;
  }
  return std::max(0.0, x);
}

// smallest_eigenvalue_from_below(M, 0, steps), its first step in closed form: from 0 the cubic
// is d and its slope -q, so the step goes to d / q (the same value, bit for bit, without the
// polynomial's latency)
double smallest_eigenvalue_from_zero(const Moments& M, int steps) {
  if (!(M.d > 0 && M.q > 0)) {
    return 0.0;  // (at or past the root at 0, or not a number)
  }
  const double x1 = M.d / M.q;
  return x1 > 0 ? smallest_eigenvalue_from_below(M, x1, steps - 1) : 0.0;
}

// smallest_eigenvalue_from_zero(M, 3) for two moments at once, by their invariants t, q, d (lane
// 0 and lane 1), in an SSE2 register: the same steps, each lane stopping where the scalar loop
// would break (a lane that stops keeps its value), so the same values bit for bit
__m128d eigenvalues_from_zero_3(__m128d t2, __m128d q2, __m128d d2) {
  const __m128d zero = _mm_setzero_pd();
  const __m128d minus_three = _mm_set1_pd(-3.0), two = _mm_set1_pd(2.0);
  // the closed-form first step, where the cubic at 0 is positive and falling
  const __m128d x1 = _mm_div_pd(d2, q2);
  __m128d active = _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(d2, zero), _mm_cmpgt_pd(q2, zero)),
                              _mm_cmpgt_pd(x1, zero));
  __m128d x = _mm_and_pd(active, x1);
  // two Newton steps: on while the cubic is positive and falling and a step makes progress
  for (int step = 0; step < 2; ++step) {
    const __m128d p =
        _mm_add_pd(_mm_mul_pd(_mm_sub_pd(_mm_mul_pd(_mm_sub_pd(t2, x), x), q2), x), d2);
    const __m128d dp =
        _mm_sub_pd(_mm_mul_pd(_mm_add_pd(_mm_mul_pd(minus_three, x), _mm_mul_pd(two, t2)), x), q2);
    const __m128d next = _mm_sub_pd(x, _mm_div_pd(p, dp));
    active =
        _mm_and_pd(active, _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(p, zero), _mm_cmplt_pd(dp, zero)),
                                      _mm_cmpgt_pd(next, x)));
    x = _mm_or_pd(_mm_and_pd(active, next), _mm_andnot_pd(active, x));
  }
  // (at least 0, as the scalar's max)
  return _mm_and_pd(_mm_cmpgt_pd(x, zero), x);
}

// the queue keys' eigenvalue bounds of merging A0 with B0 (lane 0) and A1 with B1 (lane 1):
// smallest_eigenvalue_from_zero(moments_of(the sums), 3), two pairs to an SSE2 register in the
// same arithmetic lane by lane (so the same values bit for bit), the covariance's invariants
// made and not kept (the initial keys need no more: 12.3k pairs in each of the YCB mug's parts)
void merged_key_eigenvalues_2(const Cluster& A0, const Cluster& B0, const Cluster& A1,
                              const Cluster& B1, double out[2]) {
  // a field of lane 0's pair and of lane 1's, summed over the pair's two clusters
  const auto sum = [&](auto field) {
    return _mm_add_pd(_mm_set_pd(field(A1), field(A0)), _mm_set_pd(field(B1), field(B0)));
  };
  const __m128d area = sum([](const Cluster& X) { return X.area; });
  const __m128d inv_area = _mm_div_pd(_mm_set1_pd(1.0), area);
  const __m128d cx = _mm_mul_pd(sum([](const Cluster& X) { return X.m1.x(); }), inv_area);
  const __m128d cy = _mm_mul_pd(sum([](const Cluster& X) { return X.m1.y(); }), inv_area);
  const __m128d cz = _mm_mul_pd(sum([](const Cluster& X) { return X.m1.z(); }), inv_area);
  // the covariance, m2 / area - c cᵀ
  const auto entry = [&](auto field, __m128d ci, __m128d cj) {
    return _mm_sub_pd(_mm_mul_pd(sum(field), inv_area), _mm_mul_pd(ci, cj));
  };
  const __m128d xx = entry([](const Cluster& X) { return X.m2.xx; }, cx, cx);
  const __m128d xy = entry([](const Cluster& X) { return X.m2.xy; }, cx, cy);
  const __m128d xz = entry([](const Cluster& X) { return X.m2.xz; }, cx, cz);
  const __m128d yy = entry([](const Cluster& X) { return X.m2.yy; }, cy, cy);
  const __m128d yz = entry([](const Cluster& X) { return X.m2.yz; }, cy, cz);
  const __m128d zz = entry([](const Cluster& X) { return X.m2.zz; }, cz, cz);
  const auto mul = [](__m128d a, __m128d b) { return _mm_mul_pd(a, b); };
  // its invariants, in moments_of's order of operations
  const __m128d t = _mm_add_pd(_mm_add_pd(xx, yy), zz);
  const __m128d q = _mm_sub_pd(
      _mm_add_pd(
          _mm_sub_pd(_mm_add_pd(_mm_sub_pd(mul(xx, yy), mul(xy, xy)), mul(xx, zz)), mul(xz, xz)),
          mul(yy, zz)),
      mul(yz, yz));
  const __m128d d = _mm_add_pd(_mm_sub_pd(mul(xx, _mm_sub_pd(mul(yy, zz), mul(yz, yz))),
                                          mul(xy, _mm_sub_pd(mul(xy, zz), mul(yz, xz)))),
                               mul(xz, _mm_sub_pd(mul(xy, yz), mul(yy, xz))));
  // (moments without area have invariants 0, as moments_of gives them)
  const __m128d has_area = _mm_cmpgt_pd(area, _mm_setzero_pd());
  _mm_storeu_pd(out, eigenvalues_from_zero_3(_mm_and_pd(has_area, t), _mm_and_pd(has_area, q),
                                             _mm_and_pd(has_area, d)));
}

// the merge cost of moments for a smallest eigenvalue lambda of their covariance:
// area-weighted squared distance to the plane over thickness², plus the normal spread
double cost_of(const Moments& M, double lambda, double inv_t2) {
  return lambda * M.area * inv_t2 + std::max(0.0, M.area - M.ns.norm());
}

// cost_of(merged moments of A and B, lambda), from the clusters (the same value)
double merged_cost(const Cluster& A, const Cluster& B, double lambda, double inv_t2) {
  const double area = A.area + B.area;
  return lambda * area * inv_t2 + std::max(0.0, area - (A.ns + B.ns).norm());
}

// the fitted plane of some moments
struct Fit {
  Eigen::Vector3d normal;
  Eigen::Vector3d centroid;
  double variance;  // area-weighted mean squared distance to the plane
  double cost;
};

// the plane of moments M: the covariance's smallest eigenvalue by Newton from x0 (a lower bound
// of it), its eigenvector as the kernel of C - λI, the largest cross product of two of its rows;
// the normal faces the way the faces' normals sum to
Fit fit(const Moments& M, double x0, double inv_t2) {
  Fit f;
  if (M.area <= 0) {
    f.normal = M.ns.norm() > 0 ? Eigen::Vector3d(M.ns.normalized()) : Eigen::Vector3d::UnitZ();
    f.centroid = Eigen::Vector3d::Zero();
    f.variance = 0;
    f.cost = 0;
    return f;
  }
  f.centroid = M.centroid;
  const double lambda = smallest_eigenvalue_from_below(M, x0, 32);
  const Sym3& C = M.C;
  const Eigen::Vector3d r0(C.xx - lambda, C.xy, C.xz), r1(C.xy, C.yy - lambda, C.yz),
      r2(C.xz, C.yz, C.zz - lambda);
  const std::array<Eigen::Vector3d, 3> kernels = {r0.cross(r1), r0.cross(r2), r1.cross(r2)};
  size_t best = 0;
  for (size_t k = 1; k < 3; ++k) {
    if (kernels[k].squaredNorm() > kernels[best].squaredNorm()) {
      best = k;
    }
  }
  const double n2 = kernels[best].squaredNorm();
  if (n2 > 0 && std::isfinite(n2)) {
    f.normal = kernels[best] / std::sqrt(n2);
  } else {
    // C - λI of rank below 2 (no single plane: an isotropic or degenerate spread)
    f.normal = M.ns.norm() > 0 ? Eigen::Vector3d(M.ns.normalized()) : Eigen::Vector3d::UnitZ();
  }
  if (f.normal.dot(M.ns) < 0) {
    f.normal = -f.normal;
  }
  f.variance = lambda;
  f.cost = cost_of(M, lambda, inv_t2);
  return f;
}

// an angle in [0, pi] as its cosine and sine
struct Angle {
  double c = 1, s = 0;
};

Angle angle_of(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return {a.dot(b), a.cross(b).norm()};
}

// a + b, capped at pi
Angle add(Angle a, Angle b) {
  const double s = a.s * b.c + a.c * b.s;
  const double c = a.c * b.c - a.s * b.s;
  if (s < 0 || (s == 0 && c < 0)) {
    return {-1, 0};
  }
  return {c, s};
}

// the larger of two angles
Angle larger(Angle a, Angle b) { return a.c <= b.c ? a : b; }

// a cluster's fitted plane and its bounds about it: the slab interval [lo, hi] along the
// normal, the radius about the centroid (m's, which is centroid_of(X)), the half-angle of its
// face normals' cone
void set_plane(Cluster& X, const Fit& m, double lo, double hi, double radius, Angle half) {
  X.normal = m.normal;
  X.lo = lo;
  X.hi = hi;
  X.radius = radius;
  X.cos_h = half.c;
  X.sin_h = half.s;
}

// what the merging knows of a cluster pair: both clusters' versions when it last looked, the
// key the pair then went back into the queue at (infinity: refused), and the pair's eigenvalue
// bound then (key_eigenvalue, where its plane fit starts; 32 bytes a slot with the pair's key,
// two to a cache line)
struct PairState {
  uint64_t versions = 0;
  double key = 0;
  double lambda = 0;
};

// pair states by pair key (lower id << 32 | higher id, never 0: the ids differ), open
// addressing with linear probing, each key beside its state (one cache line a probe): the
// merging looks one up at every queue pop
class PairStates {
 public:
  // no pair known, with room for about `expected` (the slots' memory kept where it is enough)
  void reset(size_t expected) {
    size_t capacity = 64;
    while (capacity < 2 * expected) {
      capacity *= 2;
    }
    slots_.assign(capacity, {});
    size_ = 0;
  }

  // the bytes its slots hold
  size_t bytes() const { return slots_.capacity() * sizeof(Slot); }

  // fetch the slot of a pair ahead of find
  void prefetch(uint64_t key) const { __builtin_prefetch(&slots_[slot(key)]); }

  // the state of a pair, or null
  const PairState* find(uint64_t key) const {
    for (size_t i = slot(key);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i].key == key) {
        return &slots_[i].state;
      }
      if (slots_[i].key == 0) {
        return nullptr;
      }
    }
  }

  // set the state of a pair
  void set(uint64_t key, const PairState& state) {
    if (2 * (size_ + 1) > slots_.size()) {
      grow();
    }
    size_t i = slot(key);
    while (slots_[i].key != 0 && slots_[i].key != key) {
      i = (i + 1) & (slots_.size() - 1);
    }
    if (slots_[i].key == 0) {
      slots_[i].key = key;
      ++size_;
    }
    slots_[i].state = state;
  }

 private:
  struct Slot {
    uint64_t key = 0;
    PairState state;
  };
  static_assert(sizeof(Slot) == 32);
  size_t slot(uint64_t key) const {
    return size_t((key * 0x9E3779B97F4A7C15ull) >> 20) & (slots_.size() - 1);
  }
  void grow() {
    std::vector<Slot> slots = std::move(slots_);
    slots_.assign(2 * slots.size(), {});
    size_ = 0;
    for (const Slot& s : slots) {
      if (s.key != 0) {
        set(s.key, s.state);
      }
    }
  }
  std::vector<Slot> slots_;
  size_t size_ = 0;
};

// what a merging run allocates, kept on each thread from run to run and call to call: a fresh
// queue's buckets grow by doubling, copying their keys each time, and a fresh memo and key array
// are new allocations to fill (the YCB mug on 2 threads 5.27 -> 5.16 ms with the queue and memo
// kept; see bench/README)
struct RunScratch {
  std::vector<RadixKey> entries;
  RadixQueue queue;
  PairStates known;
};

// a RunScratch for one run: one the thread kept, else a new one; given back for the next run
// unless its queue is not empty (a run that threw) or it holds more than kKeepBytes. (A run never
// waits on the pool, so its thread starts no other run meanwhile; if one did, it would lease a
// second scratch.)
class ScratchLease {
 public:
  static constexpr size_t kKeepBytes = size_t(16) << 20;

  ScratchLease() {
    std::vector<std::unique_ptr<RunScratch>>& kept = spares();
    if (kept.empty()) {
      scratch_ = std::make_unique<RunScratch>();
    } else {
      scratch_ = std::move(kept.back());
      kept.pop_back();
    }
  }
  ~ScratchLease() {
    const size_t bytes =
        sizeof(RadixKey) * (scratch_->entries.capacity() + scratch_->queue.capacity()) +
        scratch_->known.bytes();
    if (!scratch_->queue.empty() || bytes > kKeepBytes) {
      return;
    }
    try {
      spares().push_back(std::move(scratch_));
    } catch (...) {
      // (no room to keep it: freed)
    }
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;

  RunScratch* operator->() const { return scratch_.get(); }

 private:
  static std::vector<std::unique_ptr<RunScratch>>& spares() {
    thread_local std::vector<std::unique_ptr<RunScratch>> kept;
    return kept;
  }
  std::unique_ptr<RunScratch> scratch_;
};

// a queue entry: a pair of faces (a, b) keyed by a lower bound of its clusters' merge cost,
// ordered by cost, then a, then b
struct Entry {
  double cost;
  int32_t a, b;
};

// an entry as a radix key: a non-negative double's bits order as the double does (a NaN, which
// no sane mesh makes, goes last as infinity)
RadixKey key_of(const Entry& e) {
  const double cost = std::isnan(e.cost) ? std::numeric_limits<double>::infinity() : e.cost;
  return {cost > 0 ? std::bit_cast<uint64_t>(cost) : 0,
          (uint64_t(uint32_t(e.a)) << 32) | uint32_t(e.b)};
}

// the entry of a radix key
Entry entry_of(const RadixKey& k) {
  return {std::bit_cast<double>(k.hi), int32_t(uint32_t(k.lo >> 32)), int32_t(uint32_t(k.lo))};
}

// queue keys made in batches: the pairs' root slots and ids a, b (faces or slots), then their
// merged moments' eigenvalue bounds two at a time (merged_key_eigenvalues_2)
struct KeyBatch {
  static constexpr size_t kSize = 64;
  std::array<std::array<int32_t, 2>, kSize> roots;
  std::array<std::pair<int32_t, int32_t>, kSize> ids;
  size_t n = 0;
};

}  // namespace

int planar_cluster_parts(int64_t num_faces) {
  int parts = 1;
  while (parts < 8 && int64_t(parts) * 2 * kFacesPerPart <= num_faces) {
    parts *= 2;
  }
  return parts;
}

PlanarFaces planar_faces(const MatX3d& V_in, const MatX3i& F) {
  const int32_t nf = static_cast<int32_t>(F.rows());
  PlanarFaces out;

  // work about the bounding-box centre, so the moments keep their precision: the box in one
  // pass, then the positions moved in parallel
  const Eigen::Index nv = V_in.rows();
  Eigen::RowVector3d box_min = Eigen::RowVector3d::Zero(), box_max = Eigen::RowVector3d::Zero();
  if (nv > 0) {
    box_min = box_max = V_in.row(0);
    for (Eigen::Index i = 1; i < nv; ++i) {
      box_min = box_min.cwiseMin(V_in.row(i));
      box_max = box_max.cwiseMax(V_in.row(i));
    }
  }
  const Eigen::RowVector3d o = 0.5 * (box_min + box_max);
  out.V.resize(nv, 3);
  MatX3d& V = out.V;
  parallel_for_ranges(Eigen::Index(0), nv, Eigen::Index(8192),
                      [&](const IndexRange<Eigen::Index>& range) {
                        for (Eigen::Index i = range.begin(); i < range.end(); ++i) {
                          V.row(i) = V_in.row(i) - o;
                        }
                      });

  // the unit normal, the area and the centroid of each face (zero normal for a face of zero
  // area), in parallel
  out.normal.resize(static_cast<size_t>(nf));
  out.area.resize(static_cast<size_t>(nf));
  MatX3d centroids(nf, 3);
  parallel_for_ranges(int32_t(0), nf, int32_t(4096), [&](const IndexRange<int32_t>& range) {
    for (int32_t f = range.begin(); f < range.end(); ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), d = V.row(F(f, 2));
      const Eigen::Vector3d cross = (b - a).cross(d - a);
      const double length = cross.norm();
      out.area[size_t(f)] = 0.5 * length;
      out.normal[size_t(f)] =
          0.5 * length > 0 ? Eigen::Vector3d(cross / length) : Eigen::Vector3d::Zero();
      centroids.row(f) = (a + b + d).transpose() / 3.0;
    }
  });

  // parts of the dual graph, by a spatial split of the face centroids: their number depends on
  // the mesh's size only, never on the threads, so the result is the same for any thread count
  out.part = spatial_partition(centroids, planar_cluster_parts(nf));
  return out;
}

PlanarClusters planar_clusters(const MatX3d& V, const MatX3i& F, const FaceAdjacency& adj,
                               const PlanarClusterOptions& options) {
  return planar_clusters(planar_faces(V, F), F, adj, options);
}

AdjacentPlanarClusters adjacent_planar_clusters(const MatX3d& V, const MatX3i& F,
                                                const PlanarClusterOptions& options) {
  // the adjacency beside the faces' planes and parts (which need no adjacency), each a
  // parallel loop; on one thread the planes come second, fresh in the cache for the clustering
  AdjacentPlanarClusters out;
  PlanarFaces faces;
  const auto adjacency = [&] { out.adjacency = face_adjacency(F, V.rows()); };
  const auto planes = [&] { faces = planar_faces(V, F); };
  if (parallel_threads() > 1) {
    parallel_invoke(adjacency, planes);
  } else {
    adjacency();
    planes();
  }
  out.clusters = planar_clusters(std::move(faces), F, out.adjacency, options);
  return out;
}

PlanarClusters planar_clusters(PlanarFaces faces, const MatX3i& F, const FaceAdjacency& adj,
                               const PlanarClusterOptions& options) {
  const int32_t nf = static_cast<int32_t>(F.rows());
  if (faces.normal.size() != size_t(nf) || faces.area.size() != size_t(nf) ||
      faces.part.size() != size_t(nf)) {
    throw std::invalid_argument("planar_clusters: the planar faces are not those of F");
  }
  const double inv_t2 = 1.0 / (options.thickness * options.thickness);
  const double cos_max_angle = std::cos(options.max_angle);
  PlanarClusters out;
  const MatX3d& V = faces.V;
  const std::vector<Eigen::Vector3d>& face_normal = faces.normal;
  const std::vector<double>& face_area = faces.area;
  // the exact area moments of face f's triangle: area, ∫ p dA, ∫ p pᵀ dA, A n
  auto face_moments = [&](int32_t f, double& area, Eigen::Vector3d& m1, Sym3& m2,
                          Eigen::Vector3d& ns) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), d = V.row(F(f, 2));
    area = face_area[size_t(f)];
    const Eigen::Vector3d s = a + b + d;
    m1 = area * s / 3.0;
    // (a aᵀ + b bᵀ + d dᵀ + s sᵀ) A / 12, entry by entry
    const double k = area / 12.0;
    auto entry = [&](int i, int j) {
      return k * (a[i] * a[j] + b[i] * b[j] + d[i] * d[j] + s[i] * s[j]);
    };
    m2 = {entry(0, 0), entry(0, 1), entry(0, 2), entry(1, 1), entry(1, 2), entry(2, 2)};
    ns = area * face_normal[size_t(f)];
  };

  // The merging works in slots: the faces renumbered part by part, in face order within each
  // part, so that a part's records, sets and versions lie together in memory (where two parts'
  // faces shared cache lines, each thread's writes took the lines from the other's cache).
  // Within a part the slots order as the faces do, so ties go as in face order; the runs across
  // part borders compare the faces themselves (see run).
  // the clusters, by the slot of their lowest face; a slot's entry is written only when its face
  // starts as a cluster of its own or roots a coplanar patch (first writes cost page faults)
  const std::unique_ptr<Cluster[]> clusters =
      std::make_unique_for_overwrite<Cluster[]>(static_cast<size_t>(nf));
  // over slots, each part's set by the thread that makes its records (so the entries are in that
  // thread's cache)
  DisjointSets sets(static_cast<size_t>(nf), DisjointSets::Unset{});
  // the faces of each part, ascending: face_of_slot; and slot_of_face, its inverse (made below)
  std::vector<int32_t> face_of_slot(static_cast<size_t>(nf));
  std::vector<int32_t> slot_of_face(static_cast<size_t>(nf));
  // each cluster's members, as a list of slots: by slot, each part's lists lie in cache lines of
  // its own, which the other part's thread does not write as it merges (by face, the two parts'
  // faces shared a third of the lines)
  const std::unique_ptr<int32_t[]> member_next =
      std::make_unique_for_overwrite<int32_t[]>(static_cast<size_t>(nf));
  // face f as a cluster of its own, in slot n
  auto init_face = [&](int32_t f, int32_t n) {
    Cluster& c = clusters[size_t(n)];
    face_moments(f, c.area, c.m1, c.m2, c.ns);
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), d = V.row(F(f, 2));
    const bool has_normal = c.area > 0;
    const Eigen::Vector3d centroid = centroid_of(c);
    c.normal = has_normal ? face_normal[size_t(f)] : Eigen::Vector3d::UnitZ();
    c.cos_h = 1;
    c.sin_h = 0;
    c.has_normals = has_normal;
    c.radius = std::sqrt(std::max({(a - centroid).squaredNorm(), (b - centroid).squaredNorm(),
                                   (d - centroid).squaredNorm()}));
    // a face without a plane of its own bounds its slab by the radius
    c.lo = has_normal ? 0.0 : -c.radius;
    c.hi = has_normal ? 0.0 : c.radius;
    c.head = c.tail = n;
    member_next[size_t(n)] = -1;
  };
  auto find = [&](int32_t x) { return sets.find(x); };
  auto merged = [&](const Cluster& A, const Cluster& B) { return merged_moments(A, B); };
  // a lower bound of the merged covariance's smallest eigenvalue from 3 Newton steps: the cost
  // it gives is a lower bound of the merge's cost (queue keys need no more), and a plane fit
  // goes on from it
  auto key_eigenvalue = [](const Moments& M) { return smallest_eigenvalue_from_zero(M, 3); };

  // whether a slab [lo, hi] or a largest face angle (its cosine) breaks the bounds
  const auto breaks_bounds = [&](double lo, double hi, double min_cos) {
    return hi - lo > options.thickness || min_cos < cos_max_angle;
  };
  // whether some face of cluster X surely strays from a unit normal n by more than max_angle:
  // its faces' mean normal ns / area does (were every n·n_f at least cos max_angle, so would
  // be their area-weighted mean), by a margin far above the sums' rounding
  const double strays_cos = cos_max_angle - 1e-9;
  const auto strays = [&](const Cluster& X, const Eigen::Vector3d& n) {
    return n.dot(X.ns) < strays_cos * X.area;
  };
  // scan the member list from slot `head`: the exact slab interval and squared radius about
  // (n, c), and the largest face angle, widening lo, hi, radius2 and min_cos; stops early (and
  // returns false) at the first face where they break the bounds, as they then stay broken
  auto scan = [&](int32_t head, const Eigen::Vector3d& n, const Eigen::Vector3d& c, double& lo,
                  double& hi, double& radius2, double& min_cos) {
    for (int32_t member = head; member >= 0; member = member_next[size_t(member)]) {
      const int32_t f = face_of_slot[size_t(member)];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = V.row(F(f, k)).transpose() - c;
        const double h = n.dot(p);
        lo = std::min(lo, h);
        hi = std::max(hi, h);
        radius2 = std::max(radius2, p.squaredNorm());
      }
      const Eigen::Vector3d& n_f = face_normal[size_t(f)];
      if (n_f.x() != 0 || n_f.y() != 0 || n_f.z() != 0) {  // (zero: a face of zero area)
        min_cos = std::min(min_cos, n.dot(n_f));
      }
      if (breaks_bounds(lo, hi, min_cos)) {
        return false;
      }
    }
    return true;
  };

  // exactly coplanar neighbours join before any queue is built: faces across an edge whose
  // normals agree to rounding and whose vertices lie in each other's plane. The greedy takes
  // these zero-cost merges first anyway; in CAD models they are about half of all merges, and
  // here they cost a union each instead of queue entries, fits and re-keys
  const double flat_cos = 1 - 1e-12;
  const double flat_dist = 1e-6 * options.thickness;
  // the patches, joined as found: unions in any order give the same sets, each rooted at its
  // lowest face
  DisjointSets flat(static_cast<size_t>(nf));
  parallel_for_ranges(int32_t(0), nf, int32_t(4096), [&](const IndexRange<int32_t>& range) {
    for (int32_t f = range.begin(); f < range.end(); ++f) {
      const Eigen::Vector3d& n_f = face_normal[size_t(f)];
      for (int64_t q = adj.neighbor_offsets[size_t(f)]; q < adj.neighbor_offsets[size_t(f + 1)];
           ++q) {
        const int32_t g = adj.neighbors[size_t(q)];
        if (g <= f || n_f.dot(face_normal[size_t(g)]) < flat_cos) {
          continue;  // zero-area faces have a zero normal and never pass
        }
        // (f's vertex read only here: few pairs get this far on a scan, and the positions are
        // mostly another core's lines, each a wait)
        const Eigen::Vector3d p_f = V.row(F(f, 0)).transpose();
        bool in_plane = true;
        for (int k = 0; k < 3 && in_plane; ++k) {
          in_plane = std::abs(n_f.dot(V.row(F(g, k)).transpose() - p_f)) <= flat_dist;
        }
        if (in_plane) {
          flat.concurrent_unite(f, g);
        }
      }
    }
  });

  // the parts (planar_faces): a coplanar patch lies in the part of its lowest face (only the
  // faces under a root are written: a root's entry is read by other threads meanwhile)
  const int num_parts = planar_cluster_parts(nf);
  std::vector<int32_t>& part = faces.part;
  // (and whether each part holds a face of a patch other than its root)
  std::vector<uint8_t> part_patched(size_t(num_parts), 0);
  parallel_for_ranges(int32_t(0), nf, int32_t(8192), [&](const IndexRange<int32_t>& range) {
    for (int32_t f = range.begin(); f < range.end(); ++f) {
      const int32_t r = flat.concurrent_find(f);
      if (r != f) {
        part[size_t(f)] = part[size_t(r)];
        std::atomic_ref<uint8_t>(part_patched[size_t(part[size_t(r)])])
            .store(1, std::memory_order_relaxed);
      }
    }
  });
  // the faces of each part, ascending, and each face's slot
  std::vector<int64_t> part_offsets(size_t(num_parts) + 1, 0);
  for (int32_t f = 0; f < nf; ++f) {
    ++part_offsets[size_t(part[size_t(f)]) + 1];
  }
  for (size_t p = 0; p < size_t(num_parts); ++p) {
    part_offsets[p + 1] += part_offsets[p];
  }
  {
    std::vector<int64_t> fill(part_offsets.begin(), part_offsets.end() - 1);
    for (int32_t f = 0; f < nf; ++f) {
      const int32_t n = int32_t(fill[size_t(part[size_t(f)])]++);
      face_of_slot[size_t(n)] = f;
      slot_of_face[size_t(f)] = n;
    }
  }

  // cluster versions (merges made into each), for the memo of refused pairs, by slot (each
  // part's zeroed with its sets)
  const std::unique_ptr<uint32_t[]> version =
      std::make_unique_for_overwrite<uint32_t[]>(static_cast<size_t>(nf));
  std::atomic<int64_t> patch_merges{0};
  // the records of part p: each face as a cluster of its own, then each coplanar patch of the
  // part as one cluster, its members listed in face order, its moments summed in that order, its
  // bounds measured exactly (a patch that, by creeping along many faces, breaks the bounds stays
  // as single faces). A patch lies in its root's part, so the part's thread makes it whole.
  // Returns whether any face of the part is then in a patch (not a root of its own). For parts
  // with a face in a patch (part_patched); the others go to part_records_keyed
  const auto part_records = [&](int p) {
    const int32_t n0 = int32_t(part_offsets[size_t(p)]);
    const int32_t n1 = int32_t(part_offsets[size_t(p) + 1]);
    // every slot a set of its own at version 0, and every root (a face of its own, or a patch's
    // lowest face) a cluster of its own, in chunks that a thread with nothing else to do may
    // take
    parallel_for_ranges(n0, n1, int32_t(1024), [&](const IndexRange<int32_t>& range) {
      sets.reset(range.begin(), range.end());
      std::fill(version.get() + range.begin(), version.get() + range.end(), 0);
      for (int32_t n = range.begin(); n < range.end(); ++n) {
        const int32_t f = face_of_slot[size_t(n)];
        if (flat.root(f) == f) {
          init_face(f, n);
        }
      }
    });
    // every other face into its patch's root, in face order (the slots' order within a part);
    // the patches, by their roots' slots, as each meets its first other face
    std::vector<int32_t> patches;
    int64_t merges = 0;
    for (int32_t n = n0; n < n1; ++n) {
      const int32_t f = face_of_slot[size_t(n)];
      const int32_t r = flat.root(f);
      if (r == f) {
        continue;
      }
      const int32_t m = slot_of_face[size_t(r)];
      Cluster& P = clusters[size_t(m)];
      if (P.tail == m) {
        patches.push_back(m);
      }
      double f_area;
      Eigen::Vector3d f_m1, f_ns;
      Sym3 f_m2;
      face_moments(f, f_area, f_m1, f_m2, f_ns);
      P.area += f_area;
      P.m1 += f_m1;
      P.m2 += f_m2;
      P.ns += f_ns;
      member_next[size_t(P.tail)] = n;
      member_next[size_t(n)] = -1;
      P.tail = n;
      sets.attach(n, m);
      ++merges;
    }
    // each patch's fitted plane and its exact slab, radius and largest face angle about it
    for (const int32_t m : patches) {
      Cluster& P = clusters[size_t(m)];
      const Fit fitted = fit(moments_of(P.area, P.m1, P.m2, P.ns), 0.0, inv_t2);
      double lo = 0, hi = 0, radius2 = 0, min_cos = 1;
      if (scan(m, fitted.normal, fitted.centroid, lo, hi, radius2, min_cos)) {
        set_plane(P, fitted, lo, hi, std::sqrt(radius2),
                  {min_cos, std::sqrt(std::max(0.0, 1 - min_cos * min_cos))});
        P.has_normals = true;
        continue;
      }
      // a patch past the bounds: every face its own cluster again
      for (int32_t n = m; n >= 0;) {
        const int32_t next = member_next[size_t(n)];
        init_face(face_of_slot[size_t(n)], n);
        sets.attach(n, n);
        n = next;
        merges -= n >= 0 ? 1 : 0;
      }
    }
    patch_merges += merges;
    return merges > 0;
  };

  // each dual-graph edge once, within its part or across a border. The parts are the leaves of
  // the partition's tree, numbered so that two parts split at level L (0: the last split) differ
  // first in bit L: a border edge goes with its level. A pair within a part is of slots, one
  // across a border of faces. (Faces of two parts are never of one coplanar patch: a patch lies
  // in its lowest face's part; so only a pair within a part can be within one cluster yet)
  using Pairs = std::vector<std::pair<int32_t, int32_t>>;
  const int levels = std::countr_zero(unsigned(num_parts));
  std::vector<std::vector<Pairs>> border(static_cast<size_t>(num_parts),
                                         std::vector<Pairs>(size_t(levels)));
  // the pairs within part p, into inside, and its border edges, into border[p]: reads the sets of
  // part p's slots only, so other parts may merge meanwhile. Pairs within one patch are left
  // out (the queue's build would drop them too, but only after two finds each, and a CAD model
  // has many); where no face of the part is in a patch (a part whose patches all broke the
  // bounds: parts without any go to part_records_keyed), every slot is a root of its own and
  // the test is skipped
  const auto part_pairs = [&](int p, bool patched, Pairs& inside) {
    // (a closed mesh has 1.5 edges a face)
    inside.reserve(size_t(3 * (part_offsets[size_t(p) + 1] - part_offsets[size_t(p)]) / 2));
    for (int64_t i = part_offsets[size_t(p)]; i < part_offsets[size_t(p) + 1]; ++i) {
      const int32_t f = face_of_slot[size_t(i)];
      for (int64_t q = adj.neighbor_offsets[size_t(f)]; q < adj.neighbor_offsets[size_t(f + 1)];
           ++q) {
        const int32_t g = adj.neighbors[size_t(q)];
        if (g < f || (q > adj.neighbor_offsets[size_t(f)] && adj.neighbors[size_t(q - 1)] == g)) {
          continue;  // (each edge once, from its lower face)
        }
        const int p_g = part[size_t(g)];
        if (p_g != p) {
          border[size_t(p)][size_t(std::bit_width(unsigned(p ^ p_g)) - 1)].emplace_back(f, g);
        } else {
          const int32_t slot_g = slot_of_face[size_t(g)];
          if (!patched || sets.root(int32_t(i)) != sets.root(slot_g)) {
            inside.emplace_back(int32_t(i), slot_g);
          }
        }
      }
    }
  };

  // the batch's keys into entries, and the batch emptied
  const auto flush_keys = [&](KeyBatch& batch, std::vector<RadixKey>& entries) {
    for (size_t k = 0; k < batch.n; k += 2) {
      const Cluster& A0 = clusters[size_t(batch.roots[k][0])];
      const Cluster& B0 = clusters[size_t(batch.roots[k][1])];
      std::array<double, 2> lambda;
      if (k + 1 < batch.n) {
        merged_key_eigenvalues_2(A0, B0, clusters[size_t(batch.roots[k + 1][0])],
                                 clusters[size_t(batch.roots[k + 1][1])], lambda.data());
      } else {
        lambda[0] = key_eigenvalue(merged(A0, B0));
      }
      for (size_t j = k; j < std::min(k + 2, batch.n); ++j) {
        const double cost = merged_cost(clusters[size_t(batch.roots[j][0])],
                                        clusters[size_t(batch.roots[j][1])], lambda[j - k], inv_t2);
        entries.push_back(key_of({cost, batch.ids[j].first, batch.ids[j].second}));
      }
    }
    batch.n = 0;
  };
  // the key of merging the clusters in root slots a_root and b_root, its entry named a, b, into
  // the batch (and the batch into entries when full)
  const auto add_key = [&](KeyBatch& batch, int32_t a_root, int32_t b_root, int32_t a, int32_t b,
                           std::vector<RadixKey>& entries) {
    batch.roots[batch.n] = {a_root, b_root};
    batch.ids[batch.n++] = {a, b};
    if (batch.n == KeyBatch::kSize) {
      flush_keys(batch, entries);
    }
  };

  // the records of part p where no face of it is in a coplanar patch (every part of most scans),
  // with its pairs keyed in the same pass: each face a cluster of its own in slot order, each
  // edge within the part keyed from its higher face, right after that face's record (the lower
  // face's record then mostly still in the cache: keyed in a pass of their own, the YCB mug's
  // 12.3k pairs a part read their records back from further out), its entry named by the
  // slots, lower first, into entries; and each border edge listed from its lower face, as
  // part_pairs lists it. The same entries as run keys from part_pairs' pairs, in another order
  // (which the queue's pops do not depend on)
  const auto part_records_keyed = [&](int p, std::vector<RadixKey>& entries) {
    const int32_t n0 = int32_t(part_offsets[size_t(p)]);
    const int32_t n1 = int32_t(part_offsets[size_t(p) + 1]);
    sets.reset(n0, n1);
    std::fill(version.get() + n0, version.get() + n1, 0);
    entries.clear();
    entries.reserve(size_t(3 * (n1 - n0) / 2));
    KeyBatch batch;
    for (int32_t n = n0; n < n1; ++n) {
      const int32_t f = face_of_slot[size_t(n)];
      init_face(f, n);
      for (int64_t q = adj.neighbor_offsets[size_t(f)]; q < adj.neighbor_offsets[size_t(f + 1)];
           ++q) {
        const int32_t g = adj.neighbors[size_t(q)];
        if (q > adj.neighbor_offsets[size_t(f)] && adj.neighbors[size_t(q - 1)] == g) {
          continue;  // (each edge once)
        }
        const int p_g = part[size_t(g)];
        if (p_g != p) {
          if (g > f) {
            border[size_t(p)][size_t(std::bit_width(unsigned(p ^ p_g)) - 1)].emplace_back(f, g);
          }
        } else if (g < f) {
          const int32_t slot_g = slot_of_face[size_t(g)];
          add_key(batch, slot_g, n, slot_g, n, entries);
        }
      }
    }
    flush_keys(batch, entries);
  };

  auto pair_key = [](int32_t lo, int32_t hi) {
    return (uint64_t(uint32_t(lo)) << 32) | uint32_t(hi);
  };
  auto versions = [&](int32_t lo, int32_t hi) {
    return (uint64_t(version[size_t(lo)]) << 32) | version[size_t(hi)];
  };

  // greedy merging over a set of pairs; runs over disjoint parts may go in parallel, as they
  // touch disjoint clusters. The pairs are of slots (within a part), or of faces (`of_faces`:
  // across a border, where slots of two parts do not order as their faces do; a compile-time
  // flag, so that the runs within parts, nearly all the pops, test it nowhere: 2% of the YCB
  // mug's instructions). Ties go by face order either way: queue entries name the pair by slots
  // within a part, by faces across a border; a merge goes into the cluster of the lower lowest
  // face, and a cluster's root slot is that of its lowest face
  struct Stats {
    int64_t merges = 0, exact_checks = 0, queue_pops = 0, fits = 0, refusals = 0;
  };
  auto run = [&]<bool of_faces>(const std::vector<std::pair<int32_t, int32_t>>& pairs,
                                std::bool_constant<of_faces>, Stats& out_stats,
                                const ScratchLease& lease, bool keyed) {
    // a pair's id as a slot, and a root slot as the id that orders its cluster (its lowest face)
    const auto slot = [&](int32_t id) { return of_faces ? slot_of_face[size_t(id)] : id; };
    const auto order_id = [&](int32_t n) { return of_faces ? face_of_slot[size_t(n)] : n; };
    // the memo's key of two root slots, the one of the lower lowest face first (as lo_id, hi_id
    // below)
    const auto memo_key = [&](int32_t a, int32_t b) {
      return order_id(a) < order_id(b) ? pair_key(a, b) : pair_key(b, a);
    };
    // (counted here and handed out at the end: the runs' Stats share cache lines, and a write
    // at every pop would bounce them between the threads)
    Stats st;
    // the queue: each pair keyed by a lower bound of its merge cost, against the clusters as
    // they are now (in the arrays this thread's last run left), unless the lease's entries hold
    // the keys already (`keyed`: part_records_keyed's)
    std::vector<RadixKey>& entries = lease->entries;
    const size_t num_pairs = keyed ? entries.size() : pairs.size();
    if (!keyed) {
      entries.clear();
      entries.reserve(pairs.size());
      KeyBatch batch;
      for (const auto& [f, g] : pairs) {
        const int32_t a = find(slot(f)), b = find(slot(g));
        if (a != b) {
          add_key(batch, a, b, f, g, entries);
        }
      }
      flush_keys(batch, entries);
    }
    // (monotone: a pair goes back in only at a key above the one just taken)
    RadixQueue& queue = lease->queue;
    queue.assign(entries);
    auto top_cost = [&] { return std::bit_cast<double>(queue.top().hi); };

    // refused and re-keyed pairs, with both clusters' versions then: the same pair is met
    // again through each dual edge of a shared border, and needs no fit while refused, until
    // one side has grown, nor another entry while one with a higher key waits for it, nor its
    // key's eigenvalue bound again while neither side has grown
    PairStates& known = lease->known;
    known.reset(num_pairs);

    constexpr double kRefused = std::numeric_limits<double>::infinity();
    // note the pair of root slots lo_id, hi_id refused, while neither side grows
    const auto refuse_pair = [&](int32_t lo_id, int32_t hi_id) {
      known.set(pair_key(lo_id, hi_id), {versions(lo_id, hi_id), kRefused, 0.0});
      ++st.refusals;
    };
    // put the pair of root slots lo_id, hi_id back into the queue at `key`, its entry named by
    // its clusters' lowest faces, and note it (lambda: the key's eigenvalue bound of the pair as
    // it is now). Out of line, as merge_or_refuse below, and called with the ids: the loop's
    // code is the smaller, and no closure over its locals is made at every pop (the YCB mug
    // 0.98 of the time on 1 and on 2 threads with both; 35.0k of its 59.6k pops come here)
    const auto requeue_pair = [&](int32_t lo_id, int32_t hi_id, double key, double lambda)
        __attribute__((noinline)) {
      queue.push(key_of({key, order_id(lo_id), order_id(hi_id)}));
      known.set(pair_key(lo_id, hi_id), {versions(lo_id, hi_id), key, lambda});
    };
    // after a fit that is next in the queue: refuse the pair of root slots lo_id, hi_id, or merge
    // the cluster of the higher lowest face (hi_id) into the other. Out of line: 17.9k of the YCB
    // mug's 59.6k pops get here, and the others (re-keys and skips) run in a tighter loop without
    // its code
    const auto merge_or_refuse = [&](int32_t lo_id, int32_t hi_id, const Fit& m)
        __attribute__((noinline)) {
      Cluster& A = clusters[size_t(lo_id)];
      Cluster& B = clusters[size_t(hi_id)];
      // refuse at once when the spread is surely too wide: spread >= 2 standard deviations
      if (2.0 * std::sqrt(m.variance) > options.thickness) {
        refuse_pair(lo_id, hi_id);
        return;
      }

      // bounds of the merged slab and normal cone from the two clusters' bounds
      double lo = 0, hi = 0, radius = 0;
      bool first = true;
      for (const Cluster* X : {&A, &B}) {
        const double tilt = (m.normal - X->normal).norm();
        const Eigen::Vector3d offset = centroid_of(*X) - m.centroid;
        const double shift = m.normal.dot(offset);
        const double x_lo = shift + X->lo - tilt * X->radius;
        const double x_hi = shift + X->hi + tilt * X->radius;
        lo = first ? x_lo : std::min(lo, x_lo);
        hi = first ? x_hi : std::max(hi, x_hi);
        radius = std::max(radius, offset.norm() + X->radius);
        first = false;
      }
      // the face normals' cone about the merged normal: each cluster's cone seen from it
      Angle half;
      for (const Cluster* X : {&A, &B}) {
        if (X->has_normals) {
          half = larger(half, add(angle_of(m.normal, X->normal), {X->cos_h, X->sin_h}));
        }
      }
      const bool has_normals = A.has_normals || B.has_normals;
      const Angle angle_bound = half;

      // undecided by the bounds: refused at once where a cluster's mean face normal strays
      // past the angle (most refusals at a crease), else the members scanned for the exact values
      if (breaks_bounds(lo, hi, angle_bound.c)) {
        if (strays(A, m.normal) || strays(B, m.normal)) {
          refuse_pair(lo_id, hi_id);
          return;
        }
        ++st.exact_checks;
        double e_lo = 0, e_hi = 0, e_radius2 = 0, e_cos = 1;
        // (the cluster of less area first: a merge is mostly refused for the faces of the
        // smaller cluster that its larger partner's plane does not fit)
        const Cluster& small = A.area <= B.area ? A : B;
        const Cluster& large = A.area <= B.area ? B : A;
        if (!scan(small.head, m.normal, m.centroid, e_lo, e_hi, e_radius2, e_cos) ||
            !scan(large.head, m.normal, m.centroid, e_lo, e_hi, e_radius2, e_cos)) {
          refuse_pair(lo_id, hi_id);
          return;
        }
        lo = e_lo;
        hi = e_hi;
        radius = std::sqrt(e_radius2);
        half = {e_cos, std::sqrt(std::max(0.0, 1 - e_cos * e_cos))};
      }

      // merge the cluster of the higher lowest face into the other
      A.area += B.area;
      A.m1 += B.m1;
      A.m2 += B.m2;
      A.ns += B.ns;
      set_plane(A, m, lo, hi, radius, half);
      A.has_normals = has_normals;
      member_next[size_t(A.tail)] = B.head;
      A.tail = B.tail;
      sets.attach(hi_id, lo_id);
      ++version[size_t(lo_id)];
      ++st.merges;
    };

    // merge cheapest first, re-keying stale entries
    while (!queue.empty()) {
      const Entry e = entry_of(queue.pop());
      ++st.queue_pops;
      const int32_t a = find(slot(e.a));
      const int32_t b = find(slot(e.b));
      // the next entry's clusters and memo slot, fetched while this one is worked on (the
      // pops go all over the part, so each would wait for its loads)
      if (!queue.empty()) {
        const Entry next_e = entry_of(queue.top());
        // (a parent is mostly the root, or a step from it; the walk to the root is left to find)
        const int32_t na = sets.parent(slot(next_e.a)), nb = sets.parent(slot(next_e.b));
        __builtin_prefetch(&clusters[size_t(na)]);
        __builtin_prefetch(reinterpret_cast<const char*>(&clusters[size_t(na)]) + 64);
        __builtin_prefetch(&clusters[size_t(nb)]);
        __builtin_prefetch(reinterpret_cast<const char*>(&clusters[size_t(nb)]) + 64);
        known.prefetch(memo_key(na, nb));
      }
      if (a == b) {
        continue;
      }
      // (the root slots by their clusters' lowest faces)
      const int32_t order_a = order_id(a), order_b = order_id(b);
      const int32_t lo_id = order_a < order_b ? a : b;
      const int32_t hi_id = order_a < order_b ? b : a;
      // an entry below the key the pair went back in at is redundant even when a side has
      // grown since: that entry still waits (keys come out in order), and its key still bounds
      // the cost from below (costs only grow); a refusal holds only while neither side grows
      const PairState* seen = known.find(pair_key(lo_id, hi_id));
      if (seen && e.cost < seen->key &&
          (seen->key != kRefused || seen->versions == versions(lo_id, hi_id))) {
        continue;
      }
      Cluster& A = clusters[size_t(lo_id)];
      Cluster& B = clusters[size_t(hi_id)];

      // a stale key is re-keyed with a cheap lower bound of the cost while that exceeds the
      // queue's top; the full plane fit waits until the entry is really next. A pair re-keyed
      // since either side last grew is not stale: the same moments give the bound kept, whose
      // cost is at or below the key kept, which is at or below this entry's key (a lower entry
      // was skipped above), so it goes on to the fit from that bound (12k of the YCB mug's
      // 17.9k fits)
      const Moments M = merged(A, B);
      double lambda_lb = 0;
      if (!queue.empty()) {
        if (seen && seen->key != kRefused && seen->versions == versions(lo_id, hi_id)) {
          lambda_lb = seen->lambda;
        } else {
          lambda_lb = key_eigenvalue(M);
          const double lb = cost_of(M, lambda_lb, inv_t2);
          if (lb > e.cost && lb > top_cost()) {
            requeue_pair(lo_id, hi_id, lb, lambda_lb);
            continue;
          }
        }
      }
      // (Newton goes on from the bound to the eigenvalue)
      const Fit m = fit(M, lambda_lb, inv_t2);
      ++st.fits;
      // a stale key is a lower bound: re-key unless the true cost still beats the queue's top
      // (every other entry's true cost is at least its key, so this one is still the cheapest)
      if (m.cost > e.cost && !queue.empty() && m.cost > top_cost()) {
        requeue_pair(lo_id, hi_id, m.cost, lambda_lb);
        continue;
      }

      merge_or_refuse(lo_id, hi_id, m);
    }
    out_stats = st;
  };

  // each part on its own (in parallel), then the merges across the border of each subtree of
  // parts once both its halves are done (their clusters lie within it): subtree k of level L
  // holds parts k 2^(L+1) on, 2^(L+1) of them, and its run's Stats are
  // stats[level_start[L] + k]. A subtree ready while parts are still to start waits for a
  // thread with none left (so the parts go first, as level by level), then runs at once
  // instead of after the slowest part: the threads' idle time at the end goes to the borders
  std::vector<Stats> stats(size_t(2 * num_parts - 1));
  std::vector<int> level_start(size_t(levels) + 1, num_parts);
  for (int L = 0; L < levels; ++L) {
    level_start[size_t(L) + 1] = level_start[size_t(L)] + (num_parts >> (L + 1));
  }
  // halves of each subtree not done yet (by its Stats index)
  std::vector<std::atomic<int>> halves_left(size_t(2 * num_parts - 1));
  for (auto& h : halves_left) {
    h.store(2, std::memory_order_relaxed);
  }
  // whether the half of subtree k of level L just done was its last (acquire-release: the
  // thread that then runs the border sees the other half's merges)
  const auto last_half = [&](int L, int k) {
    return halves_left[size_t(level_start[size_t(L)] + k)].fetch_sub(
               1, std::memory_order_acq_rel) == 1;
  };
  std::atomic<int> next_part{0};  // the parts handed out
  std::mutex ready_mutex;
  std::vector<std::pair<int, int>> ready;  // (L, k): subtrees waiting for their border run
  // leave subtree (L, k) to a thread with no part left to start, if parts are still to start
  const auto defer = [&](int L, int k) {
    const std::lock_guard<std::mutex> lock(ready_mutex);
    if (next_part.load() < num_parts) {
      ready.emplace_back(L, k);
      return true;
    }
    return false;
  };
  // the merges across the border of subtree (L, k): its parts' border edges of that level
  const auto run_border = [&](int L, int k) {
    Pairs pairs;
    for (int p = k << (L + 1); p < (k + 1) << (L + 1); ++p) {
      const Pairs& from = border[size_t(p)][size_t(L)];
      pairs.insert(pairs.end(), from.begin(), from.end());
    }
    const ScratchLease lease;
    run(pairs, std::true_type{}, stats[size_t(level_start[size_t(L)] + k)], lease, false);
  };
  // node k of level L is done (level -1: part k): the border of each subtree above it whose
  // other half is done too, unless left for later
  const auto climb = [&](int L, int k) {
    while (++L < levels && last_half(L, k >>= 1) && !defer(L, k)) {
      run_border(L, k);
    }
  };
  // (each part's records and pairs made by the thread that merges it, right before: in one
  // pass with the keys where the part has no patches, else the records in chunks that a thread
  // with nothing else to do may take, then the pairs)
  parallel_for(0, num_parts, [&](int) {
    const int p = next_part.fetch_add(1);
    if (part_patched[size_t(p)] == 0) {
      const ScratchLease lease;
      part_records_keyed(p, lease->entries);
      run(Pairs{}, std::false_type{}, stats[size_t(p)], lease, true);
    } else {
      // (the lease taken after the records, whose chunks may let this thread start another
      // part meanwhile)
      Pairs inside;
      part_pairs(p, part_records(p), inside);
      const ScratchLease lease;
      run(inside, std::false_type{}, stats[size_t(p)], lease, false);
    }
    climb(-1, p);
    // no part left to start: the subtrees left waiting
    while (next_part.load() >= num_parts) {
      std::pair<int, int> subtree;
      {
        const std::lock_guard<std::mutex> lock(ready_mutex);
        if (ready.empty()) {
          break;
        }
        subtree = ready.back();
        ready.pop_back();
      }
      run_border(subtree.first, subtree.second);
      climb(subtree.first, subtree.second);
    }
  });
  out.merges = out.coplanar_merges = patch_merges.load();
  for (const Stats& s : stats) {
    out.merges += s.merges;
    out.exact_checks += s.exact_checks;
    out.queue_pops += s.queue_pops;
    out.fits += s.fits;
    out.refusals += s.refusals;
  }

  // each slot's root, in one pass up the slots: a slot's parent is a lower slot, whose root is
  // then known (within a part, merges go into the cluster of the lower lowest face, whose slots
  // are the lower ones), unless a merge across a part border linked it higher: then it is found
  std::vector<int32_t> root(static_cast<size_t>(nf));
  for (int32_t n = 0; n < nf; ++n) {
    const int32_t p = sets.parent(n);
    root[size_t(n)] = p == n ? n : p < n ? root[size_t(p)] : find(n);
  }
  // number the clusters by their lowest face
  out.face_cluster.assign(size_t(nf), -1);
  std::vector<int32_t> id(size_t(nf), -1);
  for (int32_t f = 0; f < nf; ++f) {
    const int32_t r = root[size_t(slot_of_face[size_t(f)])];
    if (id[size_t(r)] < 0) {
      id[size_t(r)] = out.num_clusters++;
    }
    out.face_cluster[size_t(f)] = id[size_t(r)];
  }
  return out;
}

}  // namespace plinth
