// Isotropic remeshing that keeps the contours (docs/method.md): the conforming extraction's
// triangles are as uneven as marching cubes' (slivers where the surface passes near a sample,
// fans in the cubes that planes cut); CGAL's isotropic remeshing evens them out while every
// edge that lies in a cutting plane (a contour's edge) stays a chain of edges on its segment
// and every vertex on a plane stays where it is.
#pragma once
#include "xsr/core/types.h"
#include "xsr/sections/sections.h"

namespace xsr {

// m: a closed triangle mesh (V #V by 3, F #F by 3); S: the sections it was reconstructed from;
// edge_length: the target edge length (world units, > 0); on: vertices within this distance of
// a plane of S count as on it. Returns the remeshed mesh with area-weighted unit vertex normals.
// Edges with both ends on one plane are constrained (split along their segment, collapsed along
// it, never flipped or moved), the input's contour points and the points on two planes are fixed; the others are split,
// collapsed, flipped, relaxed and projected back onto their patch of m (three rounds of
// PMP::isotropic_remeshing). Patches (the surface between contours) that rise less than
// edge_length from the planes keep their triangles (they would collapse into a plane); an edge
// left between two points of one plane that is no contour edge is flipped away; a patch left
// with a triangle in a plane is kept as it was, and the remeshing runs again (at most four
// rounds); an edge left in a plane with both its triangles on one side is split and its middle
// raised off the plane. stats (if given): what was not remeshed.
struct RemeshStats {
  int flat_triangles = 0;   // triangles or edges still lying in a plane (0 unless the remeshing had no room there)
  int patches = 0;          // patches of the input (1 if no section)
  int low_patches = 0;      // of them kept as they were: they rise less than edge_length from the planes
  double low_area = 0.0;    // the area of those, as a fraction of the input's
};
TriangleMesh remesh_holding_contours(const TriangleMesh& m, const Sections<3>& S, double edge_length, double on,
                                     RemeshStats* stats = nullptr);

}  // namespace xsr
