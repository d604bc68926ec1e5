// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

#include "engine/soup.h"

namespace plinth {

/// Read a PCD point cloud (v0.5-0.7; DATA ascii, binary or binary_compressed with LZF) into a
/// cloud soup: the points' x, y, z (float or double fields) in grid order, NaN where missing,
/// WIDTH x HEIGHT as the grid, and the VIEWPOINT's translation as the sensor origin. The points
/// stay in the file's frame. Every size in the header is checked against the data.
///
/// bytes: the file's content; path: its name, for messages.
Soup read_pcd(std::string_view bytes, const std::string& path);

}  // namespace plinth
