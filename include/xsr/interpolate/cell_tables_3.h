// Hermite mean value interpolation of one 3D cell at many points, arranged for the CPU: the same
// formulas as hermite_mvc (mvc_element.h) with the work shared between the boundary's triangles
// (docs/performance.md).
//
//   - Points go four at a time, one SIMD lane each (AVX2 where the processor has it, chosen at
//     run time): every pass reads an element's data once for the four.
//   - Far triangles (the midpoint rule) are one pass over the triangles, one over the edges (each
//     midpoint's kernel once, not once per triangle) and one gather per vertex over its edges.
//   - Near triangles (the 7-point rule and the exact formula) take mvc_element4.h's four-lane
//     forms of the scalar functions.
// The weights are summed in another order than hermite_mvc's, so results agree to rounding.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>
#include "xsr/interpolate/hermite_mvc.h"

namespace xsr {

// One cell's boundary in the layout the passes read; made once per cell.
struct CellTables3 {
  int nv = 0, nf = 0, ne = 0;
  std::vector<double> cx, cy, cz, d2, ax, ay, az, av;   // #F: centroid, squared diameter, (area vector) / 3, a . v0
  std::vector<double> mx, my, mz;                       // #E edge midpoints
  std::vector<int> f1, f2;                              // #E: the edge's two triangles (#F: none)
  std::vector<std::pair<int, int>> extra;               // (edge, triangle) beyond two per edge
  // Vertex i's edges: vertex_edges[vertex_start[i] .. vertex_start[i + 1]).
  std::vector<int> vertex_start, vertex_edges;
  std::vector<double> vx, vy, vz, gx, gy, gz;           // #V positions and gradients
};

CellTables3 cell_tables_3(const CellBoundary<3>& cell);

// Four doubles, one per point of a group of four (one SIMD register where the processor has it).
struct alignas(32) Lanes4 {
  double lane[4];
};

// Per-thread working memory of hermite_mvc_3x4; sized on first use for a cell. Per element, a
// Lanes4 for the four points.
struct Scratch3 {
  const CellTables3* tables = nullptr;
  std::vector<Lanes4> T, Q, tier, lambda;   // #F + 1, #E, #F, #V; tier: 1, 2 or 0 (xsr_far_tier)
  std::vector<int> near;
};

// F at the four points x[0..3], each as hermite_mvc<3>(cell, x[l], how, eps, ..., far_field) to
// rounding (out[l]; NaN where x[l] has no coordinates). `tables` = cell_tables_3(cell).
void hermite_mvc_3x4(const CellBoundary<3>& cell, const CellTables3& tables, const Vec<3>* x, Interpolation how,
                     double eps, double far_field, Scratch3& scratch, double* out);

// The same at one point.
double hermite_mvc_3(const CellBoundary<3>& cell, const CellTables3& tables, const Vec<3>& x, Interpolation how,
                     double eps, double far_field, Scratch3& scratch);

}  // namespace xsr
