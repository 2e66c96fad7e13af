// The closed boundary mesh of every cell (docs/method.md): D = 2, each cell edge split into
// segments; D = 3, each cell face triangulated by a constrained Delaunay triangulation that
// holds the clipped contours. Conforming by construction: an arrangement edge is split once
// (at the contours' crossings and at a uniform spacing) and that one chain of vertex ids serves
// every face and cell around it; a face is triangulated once and serves both cells beside it.
#pragma once
#include <array>
#include <vector>
#include "xsr/core/error.h"
#include "xsr/partition/partition_domain.h"
#include "xsr/sections/sections.h"

namespace xsr {

// A triangle corner at a contour vertex a whose gradient is adjusted (3D). The gradient g there
// (the contour's inward normal, tilted across the plane or not) is perpendicular to neither
// contour edge at a, so the Hermite term g . (x - a) would not vanish along them and the field's
// zero set would pass beside the contour, a crease at every plane once the extraction holds the
// contour. The corner takes g - sum_k shift_k (edge_k . g) instead: its directional derivative
// along each triangle edge d from a is g's minus delta . d, where delta runs linearly in angle
// across the corner's sector around a (between the two contour edges or face sides bounding
// it) from (e . g) e at a bounding contour edge e (so the field vanishes along it) to 0 at a
// face side. Two triangles sharing an edge agree along it, so the face data stay continuous.
template <int D>
struct ContourCorner {
  int simplex = -1, corner = -1;     // the corner: vertex `corner` of the cell's simplex `simplex`
  std::array<int, 2> ends{-1, -1};   // the bounding contour edges' other ends (-1: a face side)
  std::array<Vec<D>, 2> edge{Vec<D>::Zero(), Vec<D>::Zero()};    // their unit directions from a
  std::array<Vec<D>, 2> shift{Vec<D>::Zero(), Vec<D>::Zero()};   // in the face's plane
};

template <int D>
struct CellBoundaries {
  // Every boundary vertex (global ids; the first ones are the partition's vertices):
  std::vector<Vec<D>> vertices;              // #V positions
  std::vector<std::vector<int>> planes;      // sorted partition hyperplanes through each vertex
  std::vector<char> on_contour;              // lies on an input contour (2D: an interval end)
  std::vector<Vec<D>> contour_normal;        // there: the in-plane inward unit normal, else 0
  // Per cell: its closed, outward oriented boundary as #F by D simplices of global ids.
  std::vector<std::vector<std::array<int, D>>> cells;
  // Per cell (3D; 2D: empty): its triangles' corners at contour vertices (ContourCorner).
  std::vector<std::vector<ContourCorner<D>>> contour_corners;
  double spacing = 0.0;                      // the spacing used
};

// Uses options.spacing, the target edge length of the face meshes away from the contours (world
// units; 0: automatic, see default_face_spacing; the contours' own points are always kept, the
// spacing only sets how coarse the faces are away from them, which is where the evaluation's
// cost lies), and options.snap (contour points this close to an arrangement vertex or edge,
// relative to the domain diagonal, are snapped onto it). Warns where two sections' contours
// cross their common line at different points.
template <int D>
CellBoundaries<D> mesh_cell_boundaries(const Partition<D>& partition, const Sections<D>& sections,
                                       const Options& options = {}, const WarningCallback& warn = print_warning);

// The automatic face-mesh spacing: 3D, four times the median contour segment length, clamped
// to [diagonal/60, diagonal/15] (diagonal/30 without contours); 2D, diagonal/200.
template <int D>
double default_face_spacing(const Sections<D>& sections, const Box<D>& domain);

}  // namespace xsr
