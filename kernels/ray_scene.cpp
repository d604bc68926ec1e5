// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace plinth {

RTCDevice embree_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) {
      throw std::runtime_error("Embree: cannot create a device (error " +
                               std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    }
    return d;
  }();
  return device;
}

RayScene::RayScene(const MatX3d& V, const MatX3i& F) {
  RTCDevice device = embree_device();
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);

  // vertex and index buffers, allocated by Embree (with the padding it needs)
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), size_t(V.rows())));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), size_t(F.rows())));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    throw std::bad_alloc();
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      vertices[3 * v + k] = float(V(v, k));
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      indices[3 * f + k] = unsigned(F(f, k));
    }
  }

  vertices_ = vertices;
  indices_ = indices;

  // one geometry in one scene, committed once
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geometry);
  scene_ = rtcNewScene(device);
  // the best tree Embree builds (spatial splits): scenes are built once and queried millions
  // of times, and large triangles (floors, walls) beside small ones slow the default tree
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
}

RayScene::~RayScene() { rtcReleaseScene(scene_); }

namespace {

// a ray's far end in single precision (beyond float's range: infinity)
float far_limit(double t_max) {
  return t_max > 3e38 ? std::numeric_limits<float>::infinity() : float(t_max);
}

// one ray for rtcIntersect1, no hit yet
RTCRayHit ray_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, float t_near,
                  float t_far) {
  RTCRayHit rh;
  rh.ray.org_x = float(origin.x());
  rh.ray.org_y = float(origin.y());
  rh.ray.org_z = float(origin.z());
  rh.ray.dir_x = float(dir.x());
  rh.ray.dir_y = float(dir.y());
  rh.ray.dir_z = float(dir.z());
  rh.ray.tnear = t_near;
  rh.ray.tfar = t_far;
  rh.ray.mask = ~0u;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace

RayScene::Hit RayScene::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                  double t_max) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = ray_hit(origin, dir, 0.0f, far_limit(t_max));
  rtcIntersect1(scene_, &context, &rh);

  Hit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.face = int32_t(rh.hit.primID);
    hit.t = rh.ray.tfar;
    hit.n = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  }
  return hit;
}

void RayScene::intersect(std::span<const Ray> rays, std::span<BatchHit> hits) const {
  if (rays.size() != hits.size()) {
    throw std::invalid_argument("RayScene::intersect: rays and hits differ in size");
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  for (size_t begin = 0; begin < rays.size(); begin += 16) {
    const size_t n = std::min<size_t>(16, rays.size() - begin);

    // one packet: lanes past the end are invalid
    alignas(64) int valid[16];
    alignas(64) RTCRayHit16 packet;
    for (size_t k = 0; k < 16; ++k) {
      valid[k] = k < n ? -1 : 0;
      const Ray& ray = rays[begin + std::min(k, n - 1)];
      packet.ray.org_x[k] = ray.origin.x();
      packet.ray.org_y[k] = ray.origin.y();
      packet.ray.org_z[k] = ray.origin.z();
      packet.ray.dir_x[k] = ray.dir.x();
      packet.ray.dir_y[k] = ray.dir.y();
      packet.ray.dir_z[k] = ray.dir.z();
      packet.ray.tnear[k] = 0.0f;
      packet.ray.tfar[k] = ray.t_max;
      packet.ray.mask[k] = ~0u;
      packet.ray.flags[k] = 0;
      packet.ray.time[k] = 0.0f;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene_, &context, &packet);

    // the hits of the valid lanes
    for (size_t k = 0; k < n; ++k) {
      BatchHit& hit = hits[begin + k];
      if (packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) {
        hit.face = int32_t(packet.hit.primID[k]);
        hit.t = packet.ray.tfar[k];
      } else {
        hit = BatchHit{};
      }
    }
  }
}

void RayScene::all_hits(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                        int max_hits, std::vector<int32_t>& faces) const {
  faces.clear();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  float t_near = 0.0f;
  const float t_far = far_limit(t_max);
  while (int(faces.size()) < max_hits) {
    // the next hit past the last one
    RTCRayHit rh = ray_hit(origin, dir, t_near, t_far);
    rtcIntersect1(scene_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      break;
    }
    faces.push_back(int32_t(rh.hit.primID));
    // step past this hit by a few ulps of its distance (and of the origin's magnitude)
    const float scale =
        std::max({std::abs(rh.ray.tfar), float(origin.cwiseAbs().maxCoeff()), 1e-3f});
    t_near = rh.ray.tfar + scale * 1e-5f;
  }
}

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // vertex region of a
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    return a;
  }
  // vertex region of b
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    return b;
  }
  // edge region of ab
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    return a + ab * (d1 / (d1 - d3));
  }
  // vertex region of c
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    return c;
  }
  // edge region of ac
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    return a + ac * (d2 / (d2 - d6));
  }
  // edge region of bc
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  // inside the face (a degenerate triangle has va + vb + vc = 0 and ends in an edge case above)
  const double sum = va + vb + vc;
  if (!(std::abs(sum) > 0)) {
    return a;
  }
  return a + ab * (vb / sum) + ac * (vc / sum);
}

namespace {

// what a point query carries through Embree's callbacks
struct PointQueryState {
  const float* vertices;
  const unsigned* indices;
  Eigen::Vector3d p;
  RayScene::Closest best;
};

bool closest_point_callback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<PointQueryState*>(args->userPtr);
  // the candidate triangle's closest point
  const unsigned* tri = state->indices + 3 * size_t(args->primID);
  auto corner = [&](int k) {
    const float* v = state->vertices + 3 * size_t(tri[k]);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  };
  const Eigen::Vector3d q = closest_point_on_triangle(state->p, corner(0), corner(1), corner(2));
  const double d = (q - state->p).norm();
  // keep it when nearer, and shrink the search to it
  if (d < state->best.distance) {
    state->best.face = int32_t(args->primID);
    state->best.p = q;
    state->best.distance = d;
    args->query->radius = float(d);
    return true;
  }
  return false;
}

}  // namespace

RayScene::Closest RayScene::closest_point(const Eigen::Vector3d& p, double radius) const {
  PointQueryState state{vertices_, indices_, p, {}};
  RTCPointQuery query;
  query.x = float(p.x());
  query.y = float(p.y());
  query.z = float(p.z());
  query.radius = float(radius);
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene_, &query, &context, closest_point_callback, &state);
  if (state.best.distance > radius) {
    return {};
  }
  return state.best;
}

}  // namespace plinth
