// Reading and writing cross sections: the native JSON file (both dimensions), the .csl file
// of OReX / Bermano et al. (3D only), and reading the contours of a DICOM RT Structure Set
// (RTSTRUCT, 3D, through DCMTK); docs/formats.md describes them.
//
// Readers check the file's form (syntax, field types, vector lengths, counts, indices, finite
// numbers, non-zero normals) and throw InputError(file, "section K[, contour C]", problem),
// K and C counting from 0 in the order of the file. Normals are normalised on read. Geometric
// checks (points on their plane, crossings, duplicates) are validate_sections's job.
#pragma once
#include <cstddef>
#include <string>
#include <vector>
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

// Reads a sections file of either dimension; the extension picks the format: .json (2D or 3D),
// .csl (3D) or .dcm (a DICOM RT Structure Set, 3D: read_rtstruct); a file of another extension
// whose bytes 128-131 are DICOM's "DICM" is read as an RT Structure Set too. `roi` picks the
// RT Structure Set's ROI (read_rtstruct); a non-empty `roi` for another format is an
// InputError(path, "roi", ...). Throws InputError for an unreadable file, an unknown extension or
// bad content. The sections' `source` is the path.
AnySections read_any_sections(const std::string& path, const WarningCallback& warn = print_warning,
                              const std::string& roi = "");
// As read_any_sections, but throws InputError when the file holds the other dimension.
template <int D>
Sections<D> read_sections(const std::string& path, const WarningCallback& warn = print_warning,
                          const std::string& roi = "");

// One ROI (region of interest) of a DICOM RT Structure Set.
struct RtstructRoi {
  long number = 0;            // its ROI Number (3006,0022)
  std::string name;           // its ROI Name (3006,0026), "" when it has none
  std::size_t contours = 0;   // the items of its Contour Sequence (every geometric type)
};

// The contours of one ROI of a DICOM RT Structure Set (RTSTRUCT) as 3D sections, in the file's
// millimetres (patient coordinates). The ROI's CLOSED_PLANAR (and CLOSEDPLANAR_XOR) contours are
// read; contours on one plane (within 1e-4 of the diagonal of the ROI's points; any orientation)
// form one section, whose region is their even-odd fill (holes are inner contours); sections come
// in the order of their first contour. Each contour's plane is fitted (Newell's normal, or least
// squares), the contours of a section are projected onto the plane fitted to all of them (a
// warning says when that moves a point by more than 1e-6 of the diagonal); a last point equal to
// the first is dropped. `roi` is an ROI Name, or an ROI Number when no name matches; "" takes the
// file's only ROI. InputError(file, "ROI 'name' (number N), contour K", problem), K counting the
// ROI's contours from 0, for a contour that is not closed (OPEN_PLANAR, OPEN_NONPLANAR, POINT),
// not planar (by how much), has fewer than 3 points, a Contour Data count not a multiple of 3 or
// a number that is not finite; InputError(file, "", ...) for a file that is not DICOM or not an
// RT Structure Set, an unknown `roi`, and for several ROIs with `roi` "" (the message lists them).
Sections<3> read_rtstruct(const std::string& path, const std::string& roi = "",
                          const WarningCallback& warn = print_warning);
// The ROIs of an RT Structure Set, in the order of its Structure Set ROI Sequence (then ROIs that
// only its ROI Contour Sequence names). Throws as read_rtstruct for a file that is not one.
std::vector<RtstructRoi> rtstruct_rois(const std::string& path);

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
// The bytes of a DICOM file (with or without its 128-byte preamble and meta header), as
// read_rtstruct and rtstruct_rois; the sections' `source` is `name`.
Sections<3> parse_rtstruct(const std::string& bytes, const std::string& name, const std::string& roi = "",
                           const WarningCallback& warn = print_warning);
std::vector<RtstructRoi> parse_rtstruct_rois(const std::string& bytes, const std::string& name);
// Throws InputError("", "section K...", ...) for a non-finite number (JSON cannot hold one).
template <int D>
std::string to_json(const Sections<D>& s);
std::string to_csl(const Sections<3>& s);

}  // namespace xsr
