// Reading and writing cross sections: the native JSON file (both dimensions) and the .csl file
// of OReX / Bermano et al. (3D only); docs/formats.md describes both.
//
// Readers check the file's form (syntax, field types, vector lengths, counts, indices, finite
// numbers, non-zero normals) and throw InputError(file, "section K[, contour C]", problem),
// K and C counting from 0 in the order of the file. Normals are normalised on read. Geometric
// checks (points on their plane, crossings, duplicates) are validate_sections's job.
#pragma once
#include <string>
#include "xsr/core/error.h"
#include "xsr/options.h"
#include "xsr/sections/sections.h"

namespace xsr {

// Sections of either dimension, as a file holds them: `dimension` says which member is filled.
struct AnySections {
  int dimension = 0;   // 2 or 3
  Sections<2> s2;
  Sections<3> s3;
};

// Reads a sections file of either dimension; the extension picks the format: .json (2D or 3D)
// or .csl (3D). Throws InputError for an unreadable file, an unknown extension or bad content.
// The sections' `source` is the path.
AnySections read_any_sections(const std::string& path, const WarningCallback& warn = print_warning);
// As read_any_sections, but throws InputError when the file holds the other dimension.
template <int D>
Sections<D> read_sections(const std::string& path, const WarningCallback& warn = print_warning);

// Writes s to path; the extension picks the format: .json, or .csl when D = 3.
// Numbers are written so that they read back bit for bit.
// CSL: outer rings counter-clockwise and holes clockwise seen from the normal's side (contours
// are reversed where needed); a hole's parent is the smallest outer ring of its plane that
// contains it; outer or hole follows the even-odd nesting depth. The domain is not stored.
template <int D>
void write_sections(const std::string& path, const Sections<D>& s);

// String versions (tests, fuzzers). `name` stands for the file name in error messages.
AnySections parse_sections_json(const std::string& text, const std::string& name);
// CSL vertices are projected onto their plane (as OReX does; a warning says when that moves a
// vertex by more than 1e-6 of the data's diagonal). A section's origin is the point of its
// plane closest to the centroid of its vertices (to 0 when it has none). Only 2 labels
// (inside/outside) are supported: more labels (materials) are an InputError.
Sections<3> parse_csl(const std::string& text, const std::string& name, const WarningCallback& warn = print_warning);
// Throws InputError("", "section K...", ...) for a non-finite number (JSON cannot hold one).
template <int D>
std::string to_json(const Sections<D>& s);
std::string to_csl(const Sections<3>& s);

}  // namespace xsr
