// SPDX-License-Identifier: GPL-3.0-or-later
// The Princeton Shape Benchmark's classes: read from its classification files (.cla) for the
// official layout (benchmark/db/N/mN/mN.off beside benchmark/classification/v1/base/*.cla), or
// from the file name in a flat folder of `<class><k>.off` files.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace plinth {

/// The model ids of a PSB classification file and the class each is listed under (its leaf
/// class; parent classes hold no models). Throws InputError naming the file when it is not a
/// PSB classification file (the header `PSB 1`, the counts, each class's line and ids).
std::map<int, std::string> read_psb_classes(const std::filesystem::path& cla);

/// The class of the model at `source`: in the official layout (.../db/N/mN/mN.off), the class
/// its id has in the base classification's train.cla or test.cla beside db ("" when neither
/// lists it or they are absent); a file named `<class><k>.off` (letters and underscores, then
/// digits; not the PSB's m<id>), `<class>`; anything else "". Throws InputError naming a classification file that is
/// there but malformed. Thread-safe; each benchmark's files are read once.
std::string psb_class(const std::string& source);

}  // namespace plinth
