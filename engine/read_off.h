// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

#include "engine/soup.h"

namespace plinth {

/// Read an OFF file (OFF, COFF, NOFF, CNOFF, STOFF headers; counts on the header line or the
/// next; `#` comments; colours and normals after the coordinates ignored) strictly: counts must
/// match the content, coordinates be finite, indices in range. Errors name the line.
///
/// bytes: the file's content; path: its name, for messages.
Soup read_off(std::string_view bytes, const std::string& path);

}  // namespace plinth
