// Reading and writing cross sections: the native JSON file (DESIGN 3.1, both dimensions) and
// the .csl file of OReX / Bermano et al. (DESIGN 3.2, 3D only).
//
// Readers check the file's form (syntax, field types, vector lengths, counts, indices, finite
// numbers, non-zero normals) and throw InputError(file, "section K[, contour C]", problem),
// K and C counting from 0 in the order of the file. Normals are normalised on read. Geometric
// checks (points on their plane, crossings, duplicates) are validate_sections's job.
#pragma once
#include <string>
#include "xsr/sections.h"

namespace xsr {

// Sections of either dimension, as a file holds them: `dimension` says which member is filled.
struct AnySections {
  int dimension = 0;   // 2 or 3
  Sections<2> s2;
  Sections<3> s3;
};

// Reads a sections file; the extension picks the format: .json (2D or 3D) or .csl (3D).
// Throws InputError for an unreadable file, an unknown extension or bad content.
AnySections read_sections(const std::string& path);
// As read_sections, but throws InputError when the file holds the other dimension.
Sections<2> read_sections_2(const std::string& path);
Sections<3> read_sections_3(const std::string& path);

// Writes s to path; the extension picks the format: .json, or .csl when D = 3.
// Numbers are written so that they read back bit for bit.
// CSL: outer rings counter-clockwise and holes clockwise seen from the normal's side (contours
// are reversed where needed); a hole's parent is the smallest outer ring of its plane that
// contains it; outer or hole follows the even-odd nesting depth. The domain is not stored.
template <int D>
void write_sections(const Sections<D>& s, const std::string& path);

// String versions (tests, fuzzers). `name` stands for the file name in error messages.
AnySections parse_sections_json(const std::string& text, const std::string& name);
// CSL vertices are projected onto their plane (as OReX does; a warning says when that moves a
// vertex by more than 1e-6 of the data's diagonal). A section's origin is the point of its
// plane closest to the centroid of its vertices (to 0 when it has none). Only 2 labels
// (inside/outside) are supported: more labels (materials) are an InputError.
Sections<3> parse_csl(const std::string& text, const std::string& name);
// Throws InputError("", "section K...", ...) for a non-finite number (JSON cannot hold one).
template <int D>
std::string to_json(const Sections<D>& s);
std::string to_csl(const Sections<3>& s);

}  // namespace xsr
