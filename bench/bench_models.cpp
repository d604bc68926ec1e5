// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench/bench_models.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/datasets_path.h"

namespace plinth::bench {
namespace {

namespace fs = std::filesystem;

// append `part` to `scene`, vertices and faces, keeping provenance
void append(Model& scene, const Model& part) {
  Mesh& s = scene.mesh;
  const Mesh& p = part.mesh;
  const Eigen::Index v0 = s.V.rows();
  const Eigen::Index f0 = s.F.rows();
  s.V.conservativeResize(v0 + p.V.rows(), 3);
  s.V.bottomRows(p.V.rows()) = p.V;
  s.F.conservativeResize(f0 + p.F.rows(), 3);
  s.F.bottomRows(p.F.rows()) = (p.F.array() + int32_t(v0)).matrix();
  s.face_source.insert(s.face_source.end(), p.face_source.begin(), p.face_source.end());
  s.face_part.insert(s.face_part.end(), p.face_part.size(), int32_t(s.part_names.size()));
  s.part_names.push_back(part.source);
  scene.from_cloud = scene.from_cloud || part.from_cloud;
}

}  // namespace

const std::vector<BenchModel>& bench_models() {
  static const std::vector<BenchModel> models = [] {
    std::vector<BenchModel> out;
    const auto root = shared_datasets();
    std::ifstream list(std::string(PLINTH_BENCH_DIR) + "/models.bench");
    for (std::string line; std::getline(list, line);) {
      std::istringstream words(line);
      BenchModel b;
      if (!(words >> b.name >> b.source) || b.name[0] == '#') {
        continue;
      }
      // generated, a file, or a folder of parts
      if (b.source.rfind("gen:", 0) == 0) {
        b.files = {b.source};
      } else if (!root || !fs::exists(*root / b.source)) {
        std::cerr << "bench: skipping " << b.name << " (" << b.source << " not found)\n";
        continue;
      } else if (fs::is_directory(*root / b.source)) {
        for (const auto& e : fs::directory_iterator(*root / b.source)) {
          if (e.path().extension() == ".off") {
            b.files.push_back(e.path().string());
          }
        }
        std::sort(b.files.begin(), b.files.end());
      } else {
        b.files = {(*root / b.source).string()};
      }
      for (const std::string& f : b.files) {
        append(b.model, load_model(f));
      }
      b.model.source = b.source;
      out.push_back(std::move(b));
    }
    return out;
  }();
  return models;
}

}  // namespace plinth::bench
