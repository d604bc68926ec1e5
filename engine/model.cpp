// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/model.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "datasets/generated/generated_models.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/read_assimp.h"
#include "engine/read_off.h"
#include "engine/read_pcd.h"
#include "engine/read_ply.h"
#include "kernels/mesh_integrals.h"
#include "kernels/polygon_triangulation.h"

namespace plinth {
namespace {

constexpr char kGeneratedPrefix[] = "gen:";

Soup read_source(const std::string& source);

// the model files of a folder (by extension, sorted by name), read as one soup of parts
Soup read_folder(const std::string& folder) {
  static const std::vector<std::string> model_extensions = {".off",  ".ply", ".obj", ".stl", ".glb",
                                                            ".gltf", ".dae", ".fbx", ".3ds"};
  std::vector<std::string> files;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string ext = lower_extension(it->path().string());
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && std::find(model_extensions.begin(), model_extensions.end(),
                                                  ext) != model_extensions.end()) {
      files.push_back(it->path().string());
    }
  }
  if (ec) {
    throw InputError(folder, "cannot list the folder: " + ec.message());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw InputError(folder,
                     "a folder with no model files (.off, .ply, .obj, .stl, .glb, "
                     ".gltf, .dae, .fbx, .3ds)");
  }
  // each file's parts, named after the file, their faces numbered on across files
  Soup soup;
  soup.format = "folder of " + std::to_string(files.size()) + " files";
  int64_t faces = 0;
  for (const std::string& file : files) {
    Soup one = read_source(file);
    if (one.is_cloud) {
      throw InputError(file, "a point cloud in a folder of meshes: load clouds on their own");
    }
    const std::string stem = std::filesystem::path(file).filename().string();
    for (SoupPart& part : one.parts) {
      part.name = one.parts.size() == 1 ? stem : stem + ":" + part.name;
      for (int64_t& f : part.file_face) {
        f += faces;
      }
      faces += int64_t(part.num_faces());
      soup.parts.push_back(std::move(part));
    }
  }
  return soup;
}

// read any supported source into a soup
Soup read_source(const std::string& source) {
  // generated models
  if (source.rfind(kGeneratedPrefix, 0) == 0) {
    gen::GeneratedModel g;
    try {
      g = gen::generate(source.substr(sizeof(kGeneratedPrefix) - 1));
    } catch (const std::invalid_argument& e) {
      throw InputError(source, e.what());
    }
    Soup soup;
    soup.format = "generated";
    SoupPart& part = soup.parts.emplace_back();
    part.name = g.name;
    part.V = std::move(g.V);
    for (Eigen::Index f = 0; f < g.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        part.poly_indices.push_back(g.F(f, k));
      }
      part.poly_offsets.push_back(3 * (f + 1));
      part.file_face.push_back(f);
    }
    return soup;
  }

  // a folder: its model files as parts of one scene
  std::error_code ec;
  if (std::filesystem::is_directory(source, ec)) {
    return read_folder(source);
  }

  // files: plinth's own strict readers where it has one, assimp for the rest
  const std::string ext = lower_extension(source);
  if (ext == ".off") {
    return read_off(read_file_bytes(source), source);
  }
  if (ext == ".ply") {
    return read_ply(read_file_bytes(source), source);
  }
  if (ext == ".pcd") {
    return read_pcd(read_file_bytes(source), source);
  }
  check_model_file(source);
  Soup soup = read_assimp(source);
  soup.format = ext.empty() ? "assimp" : ext.substr(1);
  return soup;
}

// bounding box of the finite rows of V
void finite_bounds(const MatX3d& V, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo.setConstant(std::numeric_limits<double>::infinity());
  hi.setConstant(-std::numeric_limits<double>::infinity());
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (V.row(v).allFinite()) {
      lo = lo.cwiseMin(V.row(v).transpose());
      hi = hi.cwiseMax(V.row(v).transpose());
    }
  }
}

}  // namespace

Model load_model(const std::string& source, const LoadOptions& options) {
  return build_model(read_source(source), source, options);
}

Model load_scene(const std::vector<ScenePart>& parts, const std::string& name,
                 const LoadOptions& options) {
  if (parts.empty()) {
    throw InputError(name, "a scene with no parts");
  }
  // each part's meshes scaled and posed, named after its file, faces numbered on across parts
  Soup soup;
  soup.format = "scene of " + std::to_string(parts.size()) + " parts";
  int64_t faces = 0;
  for (const ScenePart& part : parts) {
    if (!(part.scale > 0) || !std::isfinite(part.scale)) {
      throw InputError(part.source, "a scene part's scale must be a positive number");
    }
    Soup one = read_source(part.source);
    if (one.is_cloud) {
      throw InputError(part.source, "a point cloud as a scene part: load clouds on their own");
    }
    const std::string stem = std::filesystem::path(part.source).filename().string();
    const Eigen::Matrix3d R_WP = part.X_WP.linear();
    const Eigen::RowVector3d p_WP = part.X_WP.translation().transpose();
    for (SoupPart& mesh : one.parts) {
      mesh.V = ((mesh.V * part.scale) * R_WP.transpose()).rowwise() + p_WP;
      mesh.name = one.parts.size() == 1 ? stem : stem + ":" + mesh.name;
      for (int64_t& f : mesh.file_face) {
        f += faces;
      }
      faces += int64_t(mesh.num_faces());
      soup.parts.push_back(std::move(mesh));
    }
  }
  return build_model(std::move(soup), name, options);
}

namespace {
// a size in KiB below 10 MiB, in MiB below 10 GiB, else in GiB
std::string size_text(int64_t bytes) {
  char text[32];
  if (bytes < (int64_t(10) << 20)) {
    std::snprintf(text, sizeof text, "%lld KiB", static_cast<long long>((bytes + 1023) >> 10));
  } else if (bytes < (int64_t(10) << 30)) {
    std::snprintf(text, sizeof text, "%lld MiB",
                  static_cast<long long>((bytes + (1 << 20) - 1) >> 20));
  } else {
    std::snprintf(text, sizeof text, "%.1f GiB", double(bytes) / double(int64_t(1) << 30));
  }
  return text;
}
}  // namespace

int64_t model_memory_estimate(int64_t triangles) { return 1500 * std::max<int64_t>(triangles, 0); }

int64_t model_memory_limit(const LoadOptions& options) {
  if (options.max_memory > 0) {
    return options.max_memory;
  }
  // three quarters of the machine's memory
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) {
    return std::numeric_limits<int64_t>::max();
  }
  return int64_t(pages) / 4 * 3 * int64_t(page);
}

Model build_model(Soup soup, const std::string& source, const LoadOptions& options) {
  Model model;
  model.source = source;
  model.format = soup.format;
  if (options.scale <= 0 || !std::isfinite(options.scale)) {
    throw std::invalid_argument("scale must be a positive number");
  }
  if (options.longest_side < 0 || !std::isfinite(options.longest_side)) {
    throw std::invalid_argument("longest side must be a positive number of metres");
  }

  // the caps on its size, before anything is made of it
  int64_t vertices = 0, triangles = 0;
  for (const SoupPart& part : soup.parts) {
    vertices += int64_t(part.V.rows());
    triangles += int64_t(part.poly_indices.size()) - 2 * int64_t(part.num_faces());
  }
  if (vertices > options.max_vertices) {
    throw InputError(source, "has " + std::to_string(vertices) +
                                 " vertices, more than the limit of " +
                                 std::to_string(options.max_vertices) + " (--max-vertices)");
  }
  if (triangles > options.max_triangles) {
    throw InputError(source, "has " + std::to_string(triangles) +
                                 " triangles, more than the limit of " +
                                 std::to_string(options.max_triangles) + " (--max-triangles)");
  }
  if (const int64_t need = model_memory_estimate(triangles), cap = model_memory_limit(options);
      need > cap) {
    throw InputError(source, "has " + std::to_string(triangles) + " triangles, which need about " +
                                 size_text(need) + ", more than the limit of " + size_text(cap) +
                                 " (--max-memory)");
  }

  // scale factor: given, or fitting the longest side of the bounding box
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d all_lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d all_hi = -all_lo;
  for (const SoupPart& part : soup.parts) {
    finite_bounds(part.V, lo, hi);
    all_lo = all_lo.cwiseMin(lo);
    all_hi = all_hi.cwiseMax(hi);
  }
  if (!(all_lo.array() <= all_hi.array()).all()) {
    throw InputError(source, "no finite vertex in the file");
  }
  model.scale = options.scale;
  if (options.longest_side > 0) {
    const double extent = (all_hi - all_lo).maxCoeff();
    if (extent <= 0) {
      throw InputError(source, "all vertices coincide: cannot scale to a longest side");
    }
    model.scale = options.longest_side / extent;
  }
  if (model.scale != 1.0) {
    for (SoupPart& part : soup.parts) {
      part.V *= model.scale;
    }
    soup.p_sensor *= model.scale;
  }

  Mesh& mesh = model.mesh;
  if (soup.is_cloud) {
    // organized clouds are triangulated as a grid; unorganized ones cannot be here
    const SoupPart& cloud = soup.parts.at(0);
    model.from_cloud = true;
    model.cloud_points = cloud.V.rows();
    if (soup.cloud_height <= 1) {
      throw InputError(source, "an unorganized point cloud of " + std::to_string(cloud.V.rows()) +
                                   " points and no faces: plinth meshes organized clouds "
                                   "(a WIDTH x HEIGHT grid, as depth cameras give) only");
    }
    const GridTriangulation g = grid_triangulation(cloud.V, soup.cloud_width, soup.cloud_height,
                                                   soup.p_sensor, options.grid);
    model.cloud_invalid_points = g.invalid_points;
    model.cloud_dropped_triangles = g.dropped_cells;
    mesh.V = g.V;
    mesh.F = g.F;
    mesh.file_faces = g.F.rows();
    mesh.face_source.resize(size_t(g.F.rows()));
    for (size_t f = 0; f < mesh.face_source.size(); ++f) {
      mesh.face_source[f] = int64_t(f);
    }
    mesh.face_part.assign(size_t(g.F.rows()), 0);
    mesh.part_names = {cloud.name};
  } else {
    // triangulate the polygons of every part into one vertex and face list
    Eigen::Index total_vertices = 0;
    for (const SoupPart& part : soup.parts) {
      total_vertices += part.V.rows();
    }
    mesh.V.resize(total_vertices, 3);
    std::vector<std::array<int32_t, 3>> tris;
    std::vector<int64_t> source_face;
    std::vector<int32_t> face_part;
    Eigen::Index vertex_offset = 0;
    for (size_t p = 0; p < soup.parts.size(); ++p) {
      const SoupPart& part = soup.parts[p];
      mesh.V.middleRows(vertex_offset, part.V.rows()) = part.V;
      for (size_t f = 0; f < part.num_faces(); ++f) {
        std::vector<int32_t> loop(part.poly_indices.begin() + part.poly_offsets[f],
                                  part.poly_indices.begin() + part.poly_offsets[f + 1]);
        // strict: a face listing one vertex twice is an error
        if (options.strict) {
          std::vector<int32_t> sorted = loop;
          std::sort(sorted.begin(), sorted.end());
          const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
          if (dup != sorted.end()) {
            throw InputError(source, "face " + std::to_string(part.file_face[f]) +
                                         " lists vertex " + std::to_string(*dup) +
                                         " twice (strict mode)");
          }
        }
        for (int32_t& v : loop) {
          v += static_cast<int32_t>(vertex_offset);
        }
        model.repairs.polygons_split += loop.size() > 3 ? 1 : 0;
        const size_t before = tris.size();
        triangulate_polygon(mesh.V, loop, tris);
        for (size_t t = before; t < tris.size(); ++t) {
          source_face.push_back(part.file_face[f]);
          face_part.push_back(options.parts == PartMode::kKeep ? int32_t(p) : 0);
        }
        mesh.file_faces += 1;
      }
      vertex_offset += part.V.rows();
      if (options.parts == PartMode::kKeep) {
        mesh.part_names.push_back(part.name);
      }
    }
    if (options.parts == PartMode::kMerge) {
      mesh.part_names = {soup.parts.size() == 1 ? soup.parts[0].name : "merged"};
    }
    mesh.F.resize(Eigen::Index(tris.size()), 3);
    for (size_t t = 0; t < tris.size(); ++t) {
      mesh.F.row(Eigen::Index(t)) << tris[t][0], tris[t][1], tris[t][2];
    }
    mesh.face_source = std::move(source_face);
    mesh.face_part = std::move(face_part);
  }
  if (mesh.F.rows() == 0) {
    throw InputError(source, model.from_cloud
                                 ? "no triangles: every grid cell has a missing point or is cut "
                                   "by the edge-length or depth-jump threshold"
                                 : "the file has no faces");
  }

  // weld tolerance relative to the model's size unless given
  const double diagonal = (all_hi - all_lo).norm() * model.scale;
  model.weld_tolerance =
      options.weld_tolerance >= 0 ? options.weld_tolerance : kRelativeWeldTolerance * diagonal;

  // repair, then measure
  const RepairedTopology topology = repair_mesh(mesh, model.weld_tolerance, model.repairs);
  if (mesh.F.rows() == 0) {
    throw InputError(source, "no valid triangles after repair (" +
                                 std::to_string(model.repairs.degenerate_faces) +
                                 " faces repeat a vertex)");
  }
  model.stats = measure_mesh(mesh, topology);
  model.stats.parts = static_cast<int64_t>(soup.parts.size());
  return model;
}

MeshStats measure_mesh(const Mesh& mesh, const RepairedTopology& topology) {
  MeshStats s;
  const FaceAdjacency& adj = topology.adjacency;
  const OrientResult& orient = topology.orientation;
  s.vertices = mesh.V.rows();
  s.triangles = mesh.F.rows();
  s.components = orient.num_components;
  s.bbox_min = mesh.V.colwise().minCoeff().transpose();
  s.bbox_max = mesh.V.colwise().maxCoeff().transpose();

  // edges by valence
  for (size_t e = 0; e < adj.num_edges(); ++e) {
    const int64_t valence = adj.edge_valence(e);
    s.border_edges += valence == 1 ? 1 : 0;
    s.nonmanifold_edges += valence >= 3 ? 1 : 0;
  }
  s.closed = s.border_edges == 0 && s.nonmanifold_edges == 0 && orient.conflicts == 0;

  // integrals; the volume only means something for a closed surface
  const MeshIntegrals integrals = mesh_integrals(mesh.V, mesh.F);
  s.area = integrals.area;
  s.surface_centroid = integrals.surface_centroid;
  if (s.closed) {
    s.volume = integrals.signed_volume;
    s.volume_centroid = integrals.volume_centroid;

    // genus from each component's Euler characteristic V - E + F = 2 - 2g
    const int32_t nc = orient.num_components;
    std::vector<int64_t> faces(size_t(nc), 0), edges(size_t(nc), 0), vertices(size_t(nc), 0);
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      faces[size_t(orient.component[size_t(f)])] += 1;
    }
    for (size_t e = 0; e < adj.num_edges(); ++e) {
      edges[size_t(orient.component[size_t(adj.edge_faces[size_t(adj.edge_face_offsets[e])])])] +=
          1;
    }
    std::vector<std::pair<int32_t, int32_t>> corners;  // (component, vertex)
    corners.reserve(size_t(3 * mesh.F.rows()));
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        corners.emplace_back(orient.component[size_t(f)], mesh.F(f, k));
      }
    }
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    for (const auto& [c, v] : corners) {
      vertices[size_t(c)] += 1;
    }
    int64_t genus = 0;
    for (int32_t c = 0; c < nc; ++c) {
      genus += (2 - (vertices[size_t(c)] - edges[size_t(c)] + faces[size_t(c)])) / 2;
    }
    s.genus = genus;
  }
  return s;
}

}  // namespace plinth
