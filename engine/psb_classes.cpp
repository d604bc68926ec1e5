// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/psb_classes.h"

#include <algorithm>
#include <cctype>
#include <mutex>
#include <sstream>

#include "engine/error.h"
#include "engine/file_bytes.h"

namespace plinth {
namespace {

// a whole number token from 0 up, or -1
long whole(const std::string& token) {
  if (token.empty() || token.size() > 9 ||
      !std::all_of(token.begin(), token.end(), [](char c) { return std::isdigit(c) != 0; })) {
    return -1;
  }
  return std::stol(token);
}

// the benchmark root of a model in the official layout (root/db/N/mN/mN.off), and its id
bool official_layout(const std::filesystem::path& p, std::filesystem::path& root, int& id) {
  const std::filesystem::path file = p.filename(), model_dir = p.parent_path().filename(),
                              bucket = p.parent_path().parent_path().filename(),
                              db = p.parent_path().parent_path().parent_path().filename();
  const std::string stem = file.stem().string();
  if (db != "db" || stem.size() < 2 || stem[0] != 'm' || model_dir.string() != stem) {
    return false;
  }
  const long n = whole(stem.substr(1)), b = whole(bucket.string());
  if (n < 0 || b != n / 100) {
    return false;
  }
  id = int(n);
  root = p.parent_path().parent_path().parent_path().parent_path();
  return true;
}

}  // namespace

std::map<int, std::string> read_psb_classes(const std::filesystem::path& cla) {
  std::istringstream in(read_file_bytes(cla.string()));
  const auto bad = [&](const std::string& problem) -> InputError {
    return InputError(cla.string(), "not a PSB classification file: " + problem);
  };
  // the header: PSB 1, then the class and model counts
  std::string magic, version, classes_text, models_text;
  if (!(in >> magic >> version >> classes_text >> models_text) || magic != "PSB" ||
      version != "1") {
    throw bad("it does not begin with PSB 1 and the class and model counts");
  }
  const long classes = whole(classes_text), models = whole(models_text);
  if (classes < 0 || models < 0) {
    throw bad("the class and model counts are not whole numbers");
  }
  // each class: its name, its parent, its count, then its model ids
  std::map<int, std::string> out;
  long listed = 0;
  for (long c = 0; c < classes; ++c) {
    std::string name, parent, count_text;
    if (!(in >> name >> parent >> count_text)) {
      throw bad("class " + std::to_string(c + 1) + " of " + std::to_string(classes) +
                " is missing");
    }
    const long count = whole(count_text);
    if (count < 0) {
      throw bad("class " + name + " has no model count");
    }
    for (long k = 0; k < count; ++k) {
      std::string id_text;
      const long id = (in >> id_text) ? whole(id_text) : -1;
      if (id < 0) {
        throw bad("class " + name + " lists " + std::to_string(count) + " models but not " +
                  "as many ids");
      }
      out[int(id)] = name;
    }
    listed += count;
  }
  if (listed != models) {
    throw bad("its classes list " + std::to_string(listed) + " models, its header " +
              std::to_string(models));
  }
  return out;
}

std::string psb_class(const std::string& source) {
  const std::filesystem::path p(source);
  std::filesystem::path root;
  int id = 0;
  if (official_layout(p, root, id)) {
    // the benchmark's base classification, read once per benchmark
    static std::mutex mutex;
    static std::map<std::string, std::map<int, std::string>> read;
    const std::lock_guard<std::mutex> lock(mutex);
    auto it = read.find(root.string());
    if (it == read.end()) {
      std::map<int, std::string> classes;
      for (const char* name : {"train.cla", "test.cla"}) {
        const std::filesystem::path cla = root / "classification" / "v1" / "base" / name;
        std::error_code ec;
        if (std::filesystem::is_regular_file(cla, ec)) {
          classes.merge(read_psb_classes(cla));
        }
      }
      it = read.emplace(root.string(), std::move(classes)).first;
    }
    const auto found = it->second.find(id);
    return found == it->second.end() ? "" : found->second;
  }
  // a flat folder's <class><k>.off
  const std::string stem = p.stem().string();
  size_t digits = stem.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) {
    --digits;
  }
  // (m<id> is the PSB's own naming, not a class)
  const bool named = digits > 0 && digits < stem.size() && stem.substr(0, digits) != "m" &&
                     std::all_of(stem.begin(), stem.begin() + long(digits), [](char c) {
                       return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
                     });
  return named ? stem.substr(0, digits) : "";
}

}  // namespace plinth
