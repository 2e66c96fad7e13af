// Reading and writing cross sections: the native JSON file (both dimensions), the .csl file
// of OReX / Bermano et al. (3D only), and reading the contours of a DICOM RT Structure Set
// (RTSTRUCT, 3D, through DCMTK); docs/formats.md describes them.
//
// Readers check the file's form (syntax, field types, vector lengths, counts, indices, finite
// numbers, non-zero normals, labels) and throw InputError(file, "section K[, contour C]", problem),
// K and C counting from 0 in the order of the file. Plane normals are normalised on read. Geometric
// checks (points on their plane, crossings, duplicates) are validate_sections's job.
// Labels (Section::labels): a file whose contours all have label 1 (every file without labels)
// reads with `labels` empty in every section, as a single-label file; a file with another label
// anywhere fills `labels` in every section.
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

// The contours of a DICOM RT Structure Set (RTSTRUCT) as 3D sections, in the file's
// millimetres (patient coordinates): of the ROI `roi` names (an ROI Name, or an ROI Number when
// no name matches), or with `roi` "" of every ROI. Reading every ROI of a file that holds
// several, each ROI is a label, its ROI Number (Section::labels; rtstruct_rois gives the ROIs'
// names); ROIs without contours, or whose contours are all points or open curves (markers), are
// left out with a warning, and an ROI Number below 1 or above 65535 is an
// InputError(file, "ROI 'name' (number N)", ...). One ROI read (picked, the file's only one, or
// the only one left) gives sections without labels. An ROI's CLOSED_PLANAR (and
// CLOSEDPLANAR_XOR) contours are read; contours on one plane (within 1e-4 of the diagonal of the
// points read; any orientation), of any of the ROIs read, form one section, whose region is that
// of Section's labels (one ROI: the even-odd fill, holes are inner contours; an ROI's contour
// inside another ROI's region is its own material there); sections come in the order of their
// first contour, the ROIs in the file's order. Each contour's plane is fitted (Newell's normal, or
// least squares), the contours of a section are projected onto the plane fitted to all of them (a
// warning per ROI says when that moves a point by more than 1e-6 of the diagonal); a last point
// equal to the first is dropped. InputError(file, "ROI 'name' (number N), contour K", problem), K
// counting the ROI's contours from 0, for a contour that is not closed (OPEN_PLANAR,
// OPEN_NONPLANAR, POINT), not planar (by how much), has fewer than 3 points, a Contour Data count
// not a multiple of 3 or a number that is not finite; InputError(file, "", ...) for a file that is
// not DICOM or not an RT Structure Set, an unknown `roi`, or no ROI that bounds a region (the
// message lists the ROIs).
Sections<3> read_rtstruct(const std::string& path, const std::string& roi = "",
                          const WarningCallback& warn = print_warning);
// The ROIs of an RT Structure Set, in the order of its Structure Set ROI Sequence (then ROIs that
// only its ROI Contour Sequence names), with their numbers and names: read without an ROI, a
// contour's label is its ROI's `number` ("label 3 = 'Liver'"). Throws as read_rtstruct for a
// file that is not one.
std::vector<RtstructRoi> rtstruct_rois(const std::string& path);

// Writes s to path; the extension picks the format: .json, or .csl when D = 3.
// Numbers are written so that they read back bit for bit. JSON: the contours of a section with
// labels or surface normals as {"label": K, "points": [...], "normals": [...]} (each key only
// where it applies), the others as arrays of points; a .csl file holds no normals (InputError
// for sections that have them).
// CSL: outer rings counter-clockwise and holes clockwise seen from the normal's side (contours
// are reversed where needed); a hole's parent is the smallest outer ring of its plane that
// contains it. Without labels, outer or hole follows the even-odd nesting depth and every
// component has label 1 (the header says 2 labels). With labels, a contour that is a hole by
// Section's rule (its label 0 or that of the region around it) is written as a hole of the
// smallest containing outer ring of the label around it, with that label; every other contour
// with its own label (a hole that has no such ring, a label 0 where the outside is, as a component
// of the label it leaves inside it); the header's label count is the largest label + 1 (at least
// 2). Reading the file back gives every point of the planes the same label. The domain is not
// stored. Both throw InputError("", "section K[, contour C]", ...) for labels whose count is not
// the contours' or that the reader would refuse (negative; 0 in 2D).
template <int D>
void write_sections(const std::string& path, const Sections<D>& s);

// String versions (tests, fuzzers). `name` stands for the file name in error messages.
AnySections parse_sections_json(const std::string& text, const std::string& name,
                                const WarningCallback& warn = print_warning);
// JSON: a contour is an array of points (label 1) or an object {"points": [...], "label": K,
// "normals": [...]}, K an integer >= 0 (>= 1 in 2D), 1 when absent; "normals" (optional, on every
// contour of a section or on none) the shape's outward normal at each point, non-zero, read as
// written (Section::surface_normals; validate_sections makes them unit). Keys the format does
// not know are ignored, with one warning that counts them and names the first three.
// CSL vertices are projected onto their plane (as OReX does; a warning says when that moves a
// vertex by more than 1e-6 of the data's diagonal). A section's origin is the point of its
// plane closest to the centroid of its vertices (to 0 when it has none). Labels (materials):
// the header's label count is an upper bound only (a warning says when a component's label is
// beyond it); a component's label is the material inside it, a hole (`<n>h<parent>`) takes its
// parent's label (so it is a hole of it); a component of label 0 (the outside) that is not a
// hole is read as one (one warning per file with their count); a negative label is an
// InputError naming the contour. A file whose components all have label 1 reads without labels,
// whatever its header says.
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
