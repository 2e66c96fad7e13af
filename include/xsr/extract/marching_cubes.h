// Marching cubes (docs/method.md) without a hand-typed case table: every cube face is cut by
// the marching-squares face rule (square_segments), the segments of a cube's six faces are
// chained into closed polygons, and each polygon is triangulated. Both cubes beside a face see
// the same four values, hence the same segments (traversed in opposite directions), so the
// surface is closed and every edge lies in exactly two triangles.
#pragma once
#include "xsr/core/grid.h"
#include "xsr/core/types.h"

namespace xsr {

// Zero level set of a 3D grid as a closed, consistently oriented (outward = towards f < iso),
// edge-manifold triangle mesh with unit vertex normals from central differences of the grid
// (pointing outwards, i.e. along -grad f), linearly interpolated at the crossing.
//  g    a 3D grid (dense or sparse: cubes in blocks that store nothing are skipped)
//  iso  the level; f >= iso counts as inside
// Returns V (#V by 3), F (#F by 3, counter-clockwise seen from outside) and N (#V by 3).
// Vertices are welded by grid edge, never by coordinates; crossings are kept
// crossing_margin·spacing away from the samples. Samples outside the grid (and NaN samples)
// count as outside, so a shape touching the border is capped there, crossing_margin·spacing
// beyond the last samples; the normals of those cap vertices point away from the grid along
// the capped axis. Polygons of five or more crossings (and four-gons whose both diagonals
// lie on a cube face) are fanned around an extra vertex at their vertex mean. Runs on up to
// std::thread::hardware_concurrency() threads over z-slabs; the result does not depend on the
// thread count. Throws InputError when g's block tables do not match its size.
TriangleMesh marching_cubes(const Grid<3>& g, double iso = 0.0);

}  // namespace xsr
