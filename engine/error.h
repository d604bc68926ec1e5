// SPDX-License-Identifier: GPL-3.0-or-later
// The two kinds of failure plinth reports: bad input (exit 2) and its own faults (exit 1).
#pragma once

#include <stdexcept>
#include <string>

namespace plinth {

/// Bad input: a file that is missing, malformed or unusable. The message names the file and the
/// problem; the CLI exits with code 2.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& problem)
      : std::runtime_error(file + ": " + problem), file_(file), problem_(problem) {}
  /// The file at fault.
  const std::string& file() const { return file_; }
  /// What is wrong with it.
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

}  // namespace plinth
