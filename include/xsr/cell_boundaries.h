// The closed boundary mesh of every cell (DESIGN 1.1): D = 2, each cell edge split into
// segments; D = 3, each cell face triangulated by a constrained Delaunay triangulation that
// holds the clipped contours. Conforming by construction: an arrangement edge is split once
// (at the contours' crossings and at a uniform spacing) and that one chain of vertex ids serves
// every face and cell around it; a face is triangulated once and serves both cells beside it.
#pragma once
#include <array>
#include <vector>
#include "xsr/partition_domain.h"
#include "xsr/sections.h"

namespace xsr {

struct FaceMeshOptions {
  // Target edge length of the face meshes away from the contours, in world units.
  // 0: automatic — 3D: four times the median contour segment length, clamped to
  // [diagonal/60, diagonal/15] (diagonal/30 without contours); 2D: diagonal/200. The contours'
  // own points are always kept: this spacing only sets how coarse the faces are away from them,
  // which is where the evaluation's cost lies.
  double spacing = 0.0;
  // Contour points closer than this (relative to the domain diagonal) to an arrangement vertex
  // or edge are snapped onto it.
  double snap = 1e-7;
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
  double spacing = 0.0;                      // the spacing used
};

template <int D>
CellBoundaries<D> mesh_cell_boundaries(const Partition<D>& partition, const Sections<D>& sections,
                                       const FaceMeshOptions& options = {});

// The automatic face-mesh spacing of FaceMeshOptions for these sections and this domain.
template <int D>
double default_face_spacing(const Sections<D>& sections, const Box<D>& domain);

}  // namespace xsr
