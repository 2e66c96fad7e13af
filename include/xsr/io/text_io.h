// Internal to the io/ sources (not part of the API): text file helpers and the places that
// the sections readers and writers name in their messages.
#pragma once
#include <cstddef>
#include <string>

namespace xsr::detail {

// The whole file; throws InputError(path, "", ...) when it cannot be read.
std::string read_text(const std::string& path);
// Writes text to path (binary, so as it is); throws std::runtime_error when that fails.
void write_text(const std::string& path, const std::string& text);
// The extension of the path's file name, lower case, with its dot (".json"); "" if none.
std::string extension(const std::string& path);
// Shortest text that reads back to the same double.
std::string num(double x);

// "section K" and "section K, contour C", for InputError's `where`.
std::string section_where(std::size_t k);
std::string contour_where(std::size_t k, std::size_t c);

}  // namespace xsr::detail
