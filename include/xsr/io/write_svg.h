// A 2D reconstruction as an SVG figure in the style of the thesis's Figures 6.1-6.4: the
// reconstructed shape, the cutting lines, the input intervals and optionally the reference.
#pragma once
#include <string>
#include <utility>
#include <vector>
#include "xsr/core/geometry_2.h"
#include "xsr/sections/sections.h"

namespace xsr {

struct SvgOptions {
  const MultiPolygon2* reference = nullptr;   // drawn dashed when given
  double width_px = 600;                       // image width; height follows the aspect ratio
  double margin_px = 12;                       // blank border around the domain
  bool show_lines = true;                      // the cutting lines, clipped to the domain
  std::string title;                           // <title> of the figure ("" for none)
  // Several labels: each label's region (label, region), filled in the label's own colour over
  // the reconstruction; the intervals then take their label's colour too. Empty: one colour.
  std::vector<std::pair<int, MultiPolygon2>> materials;
};

// Writes an SVG 1.1 file showing, bottom to top: the reconstruction (filled light, solid
// outline, even-odd fill so holes show), the cutting lines clipped to `domain` (thin grey),
// the reference (dashed, when given), the input intervals (thick, coloured, with end dots)
// and the domain's outline. With options.materials, each label's region and intervals in one
// colour of a fixed palette (by the label's place among the materials), with an id "label-K". World y points up (the image is flipped).
// sections: 2D sections, each contour 2 by 2; domain: the box the figure shows.
// Throws std::runtime_error when the file cannot be written or the domain is empty.
void write_svg(const std::string& path, const MultiPolygon2& reconstruction, const Sections<2>& sections,
               const Box<2>& domain, const SvgOptions& options = {});
// The same document as a string.
std::string svg_figure(const MultiPolygon2& reconstruction, const Sections<2>& sections, const Box<2>& domain,
                       const SvgOptions& options = {});

}  // namespace xsr
