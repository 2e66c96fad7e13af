// Sections files: the format by extension, or a DICOM preamble (sections_json.cpp,
// sections_csl.cpp, sections_rtstruct.cpp), and the text file helpers of io/text_io.h.
#include "xsr/io/sections_io.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include "xsr/core/error.h"
#include "xsr/io/text_io.h"

namespace xsr {
namespace detail {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot read the file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "error while reading the file");
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the file");
}

std::string extension(const std::string& path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string section_where(std::size_t k) { return "section " + std::to_string(k); }
std::string contour_where(std::size_t k, std::size_t c) {
  return section_where(k) + ", contour " + std::to_string(c);
}

}  // namespace detail

using detail::extension;
using detail::read_text;
using detail::write_text;

namespace {

// A DICOM file's bytes 128-131 (after its preamble) are "DICM".
bool has_dicom_preamble(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[132];
  return in.read(head, sizeof head) && std::string(head + 128, 4) == "DICM";
}

}  // namespace

AnySections read_any_sections(const std::string& path, const WarningCallback& warn, const std::string& roi) {
  const std::string ext = extension(path);
  const bool dicom = ext == ".dcm" || (ext != ".json" && ext != ".csl" && has_dicom_preamble(path));
  if (ext != ".json" && ext != ".csl" && !dicom)
    throw InputError(path, "", "unknown sections format '" + ext +
                                   "': expected .json, .csl or .dcm (a DICOM RT Structure Set)");
  if (!roi.empty() && !dicom)
    throw InputError(path, "roi", "an ROI is picked in a DICOM RT Structure Set (.dcm) only, not in a " + ext + " file");
  const std::string text = read_text(path);
  AnySections out;
  if (ext == ".json") {
    out = parse_sections_json(text, path, warn);
  } else if (dicom) {
    out.dimension = 3;
    out.s3 = parse_rtstruct(text, path, roi, warn);
  } else {
    out.dimension = 3;
    out.s3 = parse_csl(text, path, warn);
  }
  out.s2.source = out.s3.source = path;
  return out;
}

template <int D>
Sections<D> read_sections(const std::string& path, const WarningCallback& warn, const std::string& roi) {
  AnySections a = read_any_sections(path, warn, roi);
  if (a.dimension != D)
    throw InputError(path, "", D == 2 ? "expected 2D sections (lines), but the file holds 3D sections"
                                      : "expected 3D sections (planes), but the file holds 2D sections");
  if constexpr (D == 2) return std::move(a.s2);
  else return std::move(a.s3);
}

template <int D>
void write_sections(const std::string& path, const Sections<D>& s) {
  const std::string ext = extension(path);
  if (ext == ".json") return write_text(path, to_json(s));
  if (ext == ".csl") {
    for (const auto& sec : s.sections)
      if (!sec.surface_normals.empty())
        throw InputError(path, "", "a .csl file holds no surface normals; write .json to keep them");
    if constexpr (D == 3) return write_text(path, to_csl(s));
    throw InputError(path, "", "the .csl format holds 3D sections only; write 2D sections as .json");
  }
  throw InputError(path, "", "unknown sections format '" + ext + "': expected .json or .csl");
}

template void write_sections<2>(const std::string&, const Sections<2>&);
template void write_sections<3>(const std::string&, const Sections<3>&);
template Sections<2> read_sections<2>(const std::string&, const WarningCallback&, const std::string&);
template Sections<3> read_sections<3>(const std::string&, const WarningCallback&, const std::string&);

}  // namespace xsr
