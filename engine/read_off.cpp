// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_off.h"

#include <algorithm>

#include "engine/error.h"
#include "engine/text_scanner.h"

namespace plinth {

Soup read_off(std::string_view bytes, const std::string& path) {
  TextScanner s(bytes, path, /*hash_comments=*/true);
  if (!s.skip_blank_lines()) {
    throw InputError(path, "no content (only blank lines or comments)");
  }

  // header keyword: [ST][C][N]OFF; 4OFF and nOFF (other dimensions) and binary are refused
  const std::string_view key = s.next_token();
  const bool is_off = key.size() >= 3 && key.substr(key.size() - 3) == "OFF";
  if (!is_off) {
    s.fail("not an OFF file: expected a header such as 'OFF', found '" +
           std::string(key.substr(0, 40)) + "'");
  }
  const std::string_view prefix = key.substr(0, key.size() - 3);
  if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos) {
    s.fail("'" + std::string(key) + "' (a mesh of other than 3 dimensions) is not supported");
  }
  if (prefix.find_first_not_of("STCN") != std::string_view::npos) {
    s.fail("unknown OFF header '" + std::string(key.substr(0, 40)) + "'");
  }
  std::string_view rest = s.next_token_on_line();
  if (rest == "BINARY") {
    s.fail("binary OFF is not supported; convert it to text OFF or PLY");
  }

  // counts, on the header line or the next lines
  auto count = [&](const char* what, std::string_view token) -> int64_t {
    int64_t v = 0;
    if (token.empty()) {
      return s.next_int(what, 0, INT32_MAX);
    }
    if (!parse_int(token, v) || v < 0 || v > INT32_MAX) {
      s.fail(std::string("expected ") + what + ", found '" + std::string(token.substr(0, 40)) +
             "'");
    }
    return v;
  };
  const int64_t nv = count("the vertex count", rest);
  const int64_t nf = count("the face count", s.next_token_on_line());
  // the edge count is optional and ignored
  s.next_token_on_line();
  s.skip_line();

  // counts far beyond what the remaining bytes hold: refuse before allocating (the shortest
  // vertex line is "0 0 0\n", the shortest face "3 0 1 2\n"; half that is a safe bound, and
  // smaller shortfalls are reported at the line where the file ends)
  const int64_t left = static_cast<int64_t>(bytes.size() - std::min(bytes.size(), s.offset()));
  const int64_t need = (6 * nv + 8 * nf) / 2;
  if (need > left) {
    throw InputError(path, "the header declares " + std::to_string(nv) + " vertices and " +
                               std::to_string(nf) + " faces, which need at least " +
                               std::to_string(need) + " bytes, more than the " +
                               std::to_string(left) + " after it (truncated, or the header lies)");
  }

  Soup soup;
  soup.format = "off";
  SoupPart& part = soup.parts.emplace_back();
  part.name = "off";
  part.V.resize(nv, 3);

  // vertices: one per line, x y z first
  for (int64_t v = 0; v < nv; ++v) {
    if (!s.skip_blank_lines()) {
      throw InputError(path, "the header declares " + std::to_string(nv) +
                                 " vertices but the file ends after " + std::to_string(v) +
                                 " (line " + std::to_string(s.line()) + ")");
    }
    for (int k = 0; k < 3; ++k) {
      part.V(v, k) = s.next_double_on_line(k == 0 ? "vertex x" : k == 1 ? "vertex y" : "vertex z");
    }
    s.skip_line();
  }

  // faces: n i0 .. i(n-1), then anything (colours) to the end of the line
  part.poly_offsets.reserve(static_cast<size_t>(nf) + 1);
  part.poly_indices.reserve(static_cast<size_t>(3 * nf));
  part.file_face.reserve(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f) {
    if (!s.skip_blank_lines()) {
      throw InputError(path, "the header declares " + std::to_string(nf) +
                                 " faces but the file ends after " + std::to_string(f) + " (line " +
                                 std::to_string(s.line()) + ")");
    }
    const int64_t n = s.next_int_on_line("the face's vertex count", 1, 1 << 20);
    if (n < 3) {
      s.fail("face " + std::to_string(f) + " has " + std::to_string(n) +
             " vertices; a face needs at least 3");
    }
    for (int64_t k = 0; k < n; ++k) {
      const int64_t i = s.next_int_on_line("a vertex index", INT64_MIN, INT64_MAX);
      if (i < 0 || i >= nv) {
        s.fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
               ", but there are " + std::to_string(nv) + " vertices");
      }
      part.poly_indices.push_back(static_cast<int32_t>(i));
    }
    part.poly_offsets.push_back(static_cast<int64_t>(part.poly_indices.size()));
    part.file_face.push_back(f);
    s.skip_line();
  }
  if (!s.at_end()) {
    s.fail("unexpected content after the " + std::to_string(nf) + " faces the header declares");
  }
  return soup;
}

}  // namespace plinth
