// Making cross sections from a known shape: cut a closed mesh (3D) or a polygon (2D) by
// hyperplanes, read hyperplanes from a file, or draw random ones (xsr slice).
#pragma once
#include <string>
#include <vector>
#include "xsr/core/geometry_2.h"
#include "xsr/sections/sections.h"
#include "xsr/core/types.h"

namespace xsr {

// Reads {"planes": [{"origin": [..D..], "normal": [..D..]}, ...]} (D = 2: lines, D = 3: planes).
// Returns one Section<D> per entry with no contours and a unit normal.
// Throws InputError naming the file and "plane i" for a missing key, a wrong length, a
// non-finite number or a zero normal.
template <int D>
std::vector<Section<D>> read_planes(const std::string& path);

// Cuts a closed triangle mesh (V #V by 3, F #F by 3) by every plane (origin and normal of each
// entry of planes; their contours are ignored). Each closed polyline becomes one contour
// (#P by 3, no repeated last point, no consecutive points within 2e-6 of the mesh's diagonal,
// which reconstruct would count as one); contours are oriented
// counter-clockwise seen from the normal's side when they bound the region (even nesting
// depth) and clockwise for holes, as .csl expects. A plane that misses the mesh gives a section
// with no contours. with_normals: each contour point also gets the mesh's outward normal there
// (Section::surface_normals: the area-weighted vertex normals, interpolated over the triangle
// nearest the point, turned outwards when the mesh's triangles face inwards). Throws InputError if a cut gives
// an open polyline (the mesh is not closed).
Sections<3> slice_mesh(const TriangleMesh& closed_mesh, const std::vector<Section<3>>& planes,
                       bool with_normals = false);

// Cuts a 2D shape by lines (origin and normal of each entry): the inside intervals of each
// line, each a 2 by 2 contour (its two ends), sorted along the line's direction
// t = (-normal.y, normal.x); intervals that touch are merged, empty ones dropped. A vertex of
// the shape lying exactly on a line counts as lying on its positive side, so passing through a
// corner gives a consistent answer. with_normals: each interval end also gets the shape's
// outward normal there (Section::surface_normals: the crossed edge's).
Sections<2> slice_polygon(const MultiPolygon2& shape, const std::vector<Section<2>>& lines,
                          bool with_normals = false);

// k hyperplanes through uniform random points of the box's middle 60 % (centre ± 0.3 · sizes)
// with directions uniform on the unit sphere; deterministic for a seed (std::mt19937 and
// explicit transforms, so the same on every standard library).
template <int D>
std::vector<Section<D>> random_planes(const Box<D>& box, int k, unsigned seed);

// k parallel hyperplanes across the box's longest axis (their normal along it), at the middles of
// k equal slabs of the box: the first and last half a spacing inside it.
template <int D>
std::vector<Section<D>> parallel_planes(const Box<D>& box, int k);

// k hyperplanes spread over the box the way one samples an object's main features: k - 2 of
// them (3D, k >= 4; 2D: k - 1 for k >= 3) across the longest axis, evenly spaced over its middle 90 % and tilted
// by up to 25 degrees in random directions; the others contain the longest axis (2D: one line
// along it; 3D: two planes about 90 degrees apart), through the centre. Deterministic for a seed.
template <int D>
std::vector<Section<D>> spread_planes(const Box<D>& box, int k, unsigned seed);

}  // namespace xsr
