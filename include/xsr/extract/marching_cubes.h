// Marching cubes (docs/method.md) without a hand-typed case table: every cube face is cut by
// the marching-squares face rule (square_segments), the segments of a cube's six faces are
// chained into closed polygons, and each polygon is triangulated. Both cubes beside a face see
// the same four values, hence the same segments (traversed in opposite directions), so the
// surface is closed and every edge lies in exactly two triangles.
#pragma once
#include <array>
#include <cstdint>
#include <vector>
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
// threads threads (0 = every core, as Options::threads) over z-slabs; the result does not depend
// on the thread count. Throws InputError when g's block tables do not match its size.
TriangleMesh marching_cubes(const Grid<3>& g, double iso = 0.0, int threads = 0);

// What the plane-conforming extraction (conforming_extraction_3) meshes itself: the cubes it
// takes over (left out here) and its triangles. A triangle refers to a crossing on a grid edge
// by mc_edge_key (the vertex marching cubes puts there, so both meshes join) and to the patch's
// own vertices by patch_key. Patch vertices get area-weighted normals of their triangles.
struct CubePatch {
  std::vector<std::int64_t> cubes;                       // sorted mc_cube_id of the cubes taken over
  std::vector<std::array<std::int64_t, 3>> triangles;    // counter-clockwise seen from outside
  std::vector<Vec<3>> vertices;
};
// A sample's value as marching cubes reads it: samples beyond the grid (the padding layer, index
// -1 or size) are outside (-inf).
double mc_sample(const Grid<3>& g, int i, int j, int k);
// Cubes and edges are named by their lower corner (i, j, k), each from -1 (the padding).
std::int64_t mc_cube_id(const Grid<3>& g, int i, int j, int k);
std::int64_t mc_edge_key(const Grid<3>& g, int i, int j, int k, int axis);
// The grid edge of a key: its lower end (from -1) and its axis.
void mc_edge_of_key(const Grid<3>& g, std::int64_t key, int lower[3], int& axis);
// Where marching cubes puts the crossing on the grid edge of a key (at level iso; samples
// beyond the grid count as outside), and (t) its parameter along the edge from the lower end.
Vec<3> mc_edge_point(const Grid<3>& g, std::int64_t key, double iso = 0.0, double* t = nullptr);
constexpr std::int64_t patch_key(std::int64_t vertex) { return (std::int64_t(1) << 60) + vertex; }
// Marching cubes over every cube not in patch.cubes, joined with the patch's triangles.
TriangleMesh marching_cubes(const Grid<3>& g, double iso, const CubePatch& patch, int threads = 0);

}  // namespace xsr
