// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/file_bytes.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/error.h"

namespace plinth {

int64_t check_model_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw InputError(path, "no such file");
  }
  if (fs::is_directory(status)) {
    throw InputError(path, "is a folder, not a model file");
  }
  const auto size = fs::file_size(path, ec);
  if (ec) {
    throw InputError(path, "cannot read its size: " + ec.message());
  }
  if (size == 0) {
    throw InputError(path, "empty file (0 bytes)");
  }
  if (static_cast<int64_t>(size) > kMaxModelFileBytes) {
    throw InputError(path, "file is " + std::to_string(size) + " bytes, more than the limit of " +
                               std::to_string(kMaxModelFileBytes));
  }
  return static_cast<int64_t>(size);
}

std::string read_file_bytes(const std::string& path) {
  const int64_t size = check_model_file(path);

  // read it whole
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    throw InputError(
        path, "read " + std::to_string(in.gcount()) + " of " + std::to_string(size) + " bytes");
  }
  return bytes;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  // the temporary is per process, so that concurrent writers never share one
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    f.close();
    if (!f) {
      std::remove(tmp.c_str());
      throw InputError(path, "cannot write this file");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path, "cannot write this file");
  }
}

}  // namespace plinth
