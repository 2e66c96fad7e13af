// Errors that reach the user. InputError means bad usage or invalid input: the command line
// exits with status 2 and prints what(), which names the file, the place and the problem.
#pragma once
#include <stdexcept>
#include <string>

namespace xsr {

struct InputError : std::runtime_error {
  // file: the input's path ("" if none); where: e.g. "section 3, contour 1" ("" if the whole file).
  InputError(const std::string& file, const std::string& where, const std::string& problem)
      : std::runtime_error((file.empty() ? std::string() : file + ": ") +
                           (where.empty() ? std::string() : where + ": ") + problem) {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Warnings for usable but suspicious data; the command line prints them on stderr.
void warn(const std::string& message);
// Replaces the warning sink (default: stderr with a "warning: " prefix). Returns the old one.
using WarningSink = void (*)(const std::string&);
WarningSink set_warning_sink(WarningSink sink);

}  // namespace xsr
