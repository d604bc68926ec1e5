// SPDX-License-Identifier: GPL-3.0-or-later
// One placement query (engine/placement) for the YCB mug at a click on the TUM kitchen's small
// table (all 102 parts, 94,916 triangles, one environment), warm: both models loaded, clustered
// and prepared once. First feasible in rank order (the paper's planner) and every candidate
// through every test (--all). Beside them, the ray throughput of the inclusion queries through
// plinth's batches (and as the search answers them, the support raster first) against raw
// rtcIntersect16 on random short rays over the same scene, the
// collision test (FCL) at the query's feasible poses, and the stability kernel (settle_support).
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <memory>
#include <random>

#include "bench/bench_models.h"
#include "engine/placement.h"
#include "kernels/mesh_collision.h"
#include "kernels/settle_support.h"
#include "kernels/support_raster.h"

namespace plinth::bench {
namespace {

// the small table's top in the kitchen (Table_Small.off: x 2.34..3.05, y 3.79..4.51, top 0.848)
const Eigen::Vector3d kClick(2.69, 4.15, 0.848);

struct Scene {
  std::unique_ptr<PlacementModel> mug;
  std::unique_ptr<PlacementModel> kitchen;
};

const BenchModel* find(const std::string& name) {
  for (const BenchModel& b : bench_models()) {
    if (b.name == name) {
      return &b;
    }
  }
  return nullptr;
}

// the prepared pair, built on first use
const Scene& scene() {
  static const Scene s = [] {
    auto prepare = [](const BenchModel& b) {
      Model m = b.model;
      ClusteredModel c = cluster_model(m.mesh);
      return std::make_unique<PlacementModel>(std::move(m), std::move(c));
    };
    return Scene{prepare(*find("ycb_mug")), prepare(*find("tum_kitchen"))};
  }();
  return s;
}

void BM_Place(benchmark::State& state, bool all, bool clearance) {
  const Scene& s = scene();
  PlacementOptions options;
  options.all = all;
  options.clearance = clearance;
  PlacementResult r = place(*s.mug, *s.kitchen, kClick, options);  // warm the lazy caches
  for (auto _ : state) {
    r = place(*s.mug, *s.kitchen, kClick, options);
    benchmark::DoNotOptimize(r);
  }
  state.counters["candidates"] = double(r.candidates);
  state.counters["tested"] = double(r.evaluated);
  state.counters["placements"] = double(r.placements.size());
  state.counters["rays"] = double(r.rays);
  // the rates: candidates tested and their rays, per second
  state.SetItemsProcessed(state.iterations() * r.evaluated);
  state.counters["candidates_per_s"] =
      benchmark::Counter(double(state.iterations() * r.evaluated), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] =
      benchmark::Counter(double(state.iterations() * r.rays), benchmark::Counter::kIsRate);
}

// the table's cluster under the click
const Cluster& table_cluster() {
  const Scene& s = scene();
  const RayScene::Closest at = s.kitchen->rays().closest_point(kClick, 0.02);
  return s.kitchen->clusters()
      .clusters[size_t(s.kitchen->clusters().face_cluster[size_t(at.face)])];
}

// the inclusion rays of every candidate at the click: each object contact cluster's samples,
// posed as the search poses them, cast down at the table in batches of 32
std::vector<RayScene::Ray> inclusion_rays() {
  const Scene& s = scene();
  const RayScene::Closest at = s.kitchen->rays().closest_point(kClick, 0.02);
  const Cluster& e = table_cluster();
  std::vector<RayScene::Ray> rays;
  const double h = PlacementOptions{}.ray_window;
  for (const Cluster& o : s.mug->clusters().clusters) {
    if (!o.contact) {
      continue;
    }
    const PlaneFrame plane = s.mug->plane(o.id);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(k * M_PI / 2, e.n_M).toRotationMatrix() *
          Eigen::Quaterniond::FromTwoVectors(o.n_M, -e.n_M).toRotationMatrix();
      const Eigen::Vector3d t = at.p - R * o.p_MC;
      for (const SurfaceSample& q : s.mug->samples(o.id)) {
        const Eigen::Vector3d p = R * (plane.origin + q.uw.x() * plane.u + q.uw.y() * plane.w) + t;
        rays.push_back({(p + h * e.n_M).cast<float>(), (-e.n_M).cast<float>(), float(2 * h)});
      }
    }
  }
  return rays;
}

void BM_InclusionRays(benchmark::State& state) {
  const std::vector<RayScene::Ray> rays = inclusion_rays();
  std::vector<RayScene::BatchHit> hits(rays.size());
  const RayScene& kitchen = scene().kitchen->rays();
  for (auto _ : state) {
    for (size_t b = 0; b < rays.size(); b += 32) {
      const size_t n = std::min<size_t>(32, rays.size() - b);
      kitchen.intersect(std::span(rays).subspan(b, n), std::span(hits).subspan(b, n));
    }
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
  state.counters["rays"] = double(rays.size());
}

// the same downward queries answered as the search answers them: the table cluster's support
// raster where it decides, Embree for the rest, in batches of 32. Counted: queries per second,
// the share the raster decides, and any raster answer that is not the ray's (must be 0)
void BM_InclusionQueries(benchmark::State& state) {
  const Scene& s = scene();
  const std::vector<RayScene::Ray> rays = inclusion_rays();
  const Cluster& e = table_cluster();
  const double h = PlacementOptions{}.ray_window;
  const SupportRaster* raster = s.kitchen->support_raster(e.id, h);
  if (raster == nullptr) {
    state.SkipWithError("no support raster for the table's cluster");
    return;
  }
  // each ray's point on the common plane, in the cluster's coordinates
  std::vector<Eigen::Vector2d> uw;
  for (const RayScene::Ray& r : rays) {
    const Eigen::Vector3d d = r.origin.cast<double>() - h * e.n_M - e.p_MC;
    uw.emplace_back(d.dot(e.u_M), d.dot(e.w_M));
  }
  const RayScene& kitchen = s.kitchen->rays();
  // (checked once against the rays: the face met first, or none)
  std::vector<RayScene::BatchHit> truth(rays.size());
  kitchen.intersect(rays, truth);
  int64_t decided = 0, disagree = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    if (const std::optional<RasterHit> known = raster->down_hit(uw[k])) {
      ++decided;
      disagree += known->face == truth[k].face ? 0 : 1;
    }
  }
  std::vector<RayScene::Ray> left;
  std::vector<RayScene::BatchHit> hits;
  for (auto _ : state) {
    int64_t met = 0;
    for (size_t b = 0; b < rays.size(); b += 32) {
      const size_t n = std::min<size_t>(32, rays.size() - b);
      left.clear();
      for (size_t k = b; k < b + n; ++k) {
        if (const std::optional<RasterHit> known = raster->down_hit(uw[k])) {
          met += known->face >= 0 ? 1 : 0;
        } else {
          left.push_back(rays[k]);
        }
      }
      hits.resize(left.size());
      kitchen.intersect(left, hits);
      for (const RayScene::BatchHit& hit : hits) {
        met += hit.face >= 0 ? 1 : 0;
      }
    }
    benchmark::DoNotOptimize(met);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
  state.counters["queries"] = double(rays.size());
  state.counters["raster_share"] = double(decided) / double(rays.size());
  state.counters["disagree"] = double(disagree);
}

// raw Embree on the very same inclusion rays: plinth's batching overhead is the difference
void BM_RawEmbree16SameRays(benchmark::State& state) {
  const std::vector<RayScene::Ray> rays = inclusion_rays();
  std::vector<RTCRayHit16> batch((rays.size() + 15) / 16);
  for (size_t k = 0; k < rays.size(); ++k) {
    RTCRayHit16& p = batch[k / 16];
    const size_t l = k % 16;
    p.ray.org_x[l] = rays[k].origin.x();
    p.ray.org_y[l] = rays[k].origin.y();
    p.ray.org_z[l] = rays[k].origin.z();
    p.ray.dir_x[l] = rays[k].dir.x();
    p.ray.dir_y[l] = rays[k].dir.y();
    p.ray.dir_z[l] = rays[k].dir.z();
    p.ray.tnear[l] = 0.0f;
    p.ray.mask[l] = ~0u;
    p.ray.flags[l] = 0;
    p.ray.time[l] = 0.0f;
  }
  alignas(64) int valid[16];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  const RTCScene handle = scene().kitchen->rays().handle();
  for (auto _ : state) {
    for (size_t b = 0; b < batch.size(); ++b) {
      for (int l = 0; l < 16; ++l) {
        valid[l] = b * 16 + size_t(l) < rays.size() ? -1 : 0;
        batch[b].ray.tfar[l] = rays[std::min(b * 16 + size_t(l), rays.size() - 1)].t_max;
        batch[b].hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, handle, &context, &batch[b]);
    }
    benchmark::DoNotOptimize(batch.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
}

// the same rays one at a time (rtcIntersect1)
void BM_SingleRaysSameRays(benchmark::State& state) {
  const std::vector<RayScene::Ray> rays = inclusion_rays();
  const RayScene& kitchen = scene().kitchen->rays();
  for (auto _ : state) {
    int64_t hits = 0;
    for (const RayScene::Ray& r : rays) {
      hits += kitchen.intersect(r.origin.cast<double>(), r.dir.cast<double>(), r.t_max).face >= 0;
    }
    benchmark::DoNotOptimize(hits);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
}

// raw Embree: rtcIntersect16 packets of random 24 mm rays with origins over the scene's box
void BM_RawEmbree16(benchmark::State& state) {
  const PlacementModel& kitchen = *scene().kitchen;
  const Eigen::AlignedBox3d& box = kitchen.bounds();
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), n(-1.0f, 1.0f);
  const int packets = 4096;
  std::vector<RTCRayHit16> batch(packets);
  for (RTCRayHit16& p : batch) {
    for (int k = 0; k < 16; ++k) {
      Eigen::Vector3f d(n(rng), n(rng), n(rng));
      d.normalize();
      const Eigen::Vector3f o =
          (box.min() +
           (box.max() - box.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))))
              .cast<float>();
      p.ray.org_x[k] = o.x();
      p.ray.org_y[k] = o.y();
      p.ray.org_z[k] = o.z();
      p.ray.dir_x[k] = d.x();
      p.ray.dir_y[k] = d.y();
      p.ray.dir_z[k] = d.z();
      p.ray.tnear[k] = 0.0f;
      p.ray.mask[k] = ~0u;
      p.ray.flags[k] = 0;
      p.ray.time[k] = 0.0f;
    }
  }
  alignas(64) int valid[16];
  std::fill(valid, valid + 16, -1);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  for (auto _ : state) {
    for (RTCRayHit16& p : batch) {
      for (int k = 0; k < 16; ++k) {
        p.ray.tfar[k] = 0.024f;
        p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, kitchen.rays().handle(), &context, &p);
    }
    benchmark::DoNotOptimize(batch.data());
  }
  state.SetItemsProcessed(state.iterations() * packets * 16);
}

// the collision test alone: the mug's tree against the kitchen's at each feasible pose of the
// query (every candidate), lifted by the 1 mm lift margin as the search does
void BM_Collision(benchmark::State& state) {
  const Scene& s = scene();
  PlacementOptions options;
  options.all = true;
  options.clearance = false;
  const PlacementResult r = place(*s.mug, *s.kitchen, kClick, options);
  std::vector<Eigen::Isometry3d> poses;
  for (const Placement& p : r.placements) {
    Eigen::Isometry3d X_WO = p.X_WO;
    X_WO.translation().z() += options.lift_margin;
    poses.push_back(X_WO);
  }
  int64_t collided = 0;
  for (auto _ : state) {
    for (const Eigen::Isometry3d& X_WO : poses) {
      collided += meshes_collide(s.mug->collision(), X_WO, s.kitchen->collision(),
                                 Eigen::Isometry3d::Identity())
                      ? 1
                      : 0;
    }
  }
  state.SetItemsProcessed(state.iterations() * int64_t(poses.size()));
  state.counters["poses"] = double(poses.size());
  benchmark::DoNotOptimize(collided);
}

// the stability kernel alone: settle_support on a captured bottom's supported samples (400
// points of a 6 cm disk, 0.3 mm of noise, tilted 1 degree), the gravity line near its middle
void BM_SettleSupport(benchmark::State& state) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<Eigen::Vector3d> points;
  while (points.size() < 400) {
    const Eigen::Vector2d p(0.03 * unit(random), 0.03 * unit(random));
    if (p.norm() <= 0.03) {
      points.emplace_back(p.x(), p.y(), 0.0003 * unit(random) + std::tan(0.0175) * p.x());
    }
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(settle_support(points, {0.002, -0.001}, 0.00025, 0.05));
  }
  state.SetItemsProcessed(state.iterations() * int64_t(points.size()));
}
BENCHMARK(BM_SettleSupport)
    ->Name("Stability/settle_support/400_points")
    ->Unit(benchmark::kMicrosecond);

const bool registered = [] {
  if (!find("ycb_mug") || !find("tum_kitchen")) {
    return false;  // the shared datasets are absent
  }
  for (const bool clearance : {true, false}) {
    const std::string suffix = clearance ? "" : "_no_clearance";
    benchmark::RegisterBenchmark(("Place/ycb_mug_on_tum_kitchen/first_feasible" + suffix).c_str(),
                                 BM_Place, false, clearance)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("Place/ycb_mug_on_tum_kitchen/all" + suffix).c_str(), BM_Place,
                                 true, clearance)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("Collision/ycb_mug_on_tum_kitchen/feasible_poses", BM_Collision)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Rays/inclusion_batches/tum_kitchen", BM_InclusionRays)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Rays/inclusion_queries_raster_then_rays/tum_kitchen",
                               BM_InclusionQueries)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Rays/raw_rtcIntersect16_same_rays/tum_kitchen",
                               BM_RawEmbree16SameRays)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Rays/single_rtcIntersect1_same_rays/tum_kitchen",
                               BM_SingleRaysSameRays)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Rays/raw_rtcIntersect16/tum_kitchen", BM_RawEmbree16)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace plinth::bench
