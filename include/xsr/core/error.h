// Errors and warnings that reach the user. InputError means bad usage or invalid input: the
// command line exits with status 2 and prints what(), which names the file, the place and the
// problem; Python raises ValueError with the same text.
#pragma once
#include <stdexcept>
#include <string>

namespace xsr {

struct InputError : std::runtime_error {
  // file: the input's path ("" if none); where: the place in it ("section 3, contour 1"), or the
  // option (as named in Options, e.g. "resolution"); "" if the whole file.
  InputError(const std::string& file, const std::string& where, const std::string& problem)
      : std::runtime_error((file.empty() ? std::string() : file + ": ") +
                           (where.empty() ? std::string() : where + ": ") + problem),
        file(file), where(where), problem(problem) {}
  explicit InputError(const std::string& message) : std::runtime_error(message), problem(message) {}
  std::string file, where, problem;
};

// The default for stages called on their own with no warning callback: "warning: ..." on stderr.
void print_warning(const std::string& message);

}  // namespace xsr
