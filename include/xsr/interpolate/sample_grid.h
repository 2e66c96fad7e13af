// Sampling the interpolated field on the grid, densely or only near its zero set
// (Options::sampling, docs/performance.md).
//
// Sparse sampling works on the blocks of 8^D samples of Grid. It evaluates the block corners,
// then refines cubes of side 8, 4, 2, 1 spacings: a cube is refined when the zero set may pass
// through it, i.e. when
//   - its corner values differ in sign (or one has no value), or
//   - min |F(corner)| <= L * (sqrt(D)/2) * side: every point of the cube lies within
//     (sqrt(D)/2) * side of a corner, so where F changes by at most L per unit length the
//     cube's sign is the corners' sign; or
//   - a contour passes through it (so a contour is sampled exactly as densely as by dense
//     sampling, however small it is against the cube).
// L = sampling_lipschitz_factor * the field's largest slope on the face meshes (the largest
// |gradient| at a face vertex, its corner copies left out, and the largest |f_i - f_j| /
// |v_i - v_j| along a face-mesh edge). The interpolant is a weighted mean of these data and their affine extensions, so its
// slope is of the same order but not bounded by it (beside a sign change it was measured 9
// times steeper). The factor 2.0 is what the measurements support: against dense sampling (the
// five meshes of libcgal-demo, 12 spread and 7 random planes, 3 seeds each, both gradients
// distance and surface, both interpolations hermite and across: 120 grids at resolution 64),
// no grid edge where the sign changes lacks a value with 2.0; with 1.0 such edges (and samples
// settled on the wrong side) were found on 21 of the 120, with 1.5 on 2 (docs/performance.md).
// A refined cube whose corners agree in sign settles its child c at once, before the child's
// other corners are evaluated, when |F| at corner c (the parent's corner c) exceeds the same
// L * (sqrt(D)/2) * side: the child's diagonal is the parent's half diagonal. Every other cube
// is settled: its samples keep its corners' sign as ±inf without being evaluated.
// The last level goes sample by sample: a corner p of a refined unit cube whose parent's (side
// 2) corners agree in sign keeps that sign unevaluated when |F(q)| > L |p - q| at one of them
// (the same bound, at the sample's own distance); the other corners are evaluated. Such a
// sample that ends up beside a sample of the other side is evaluated after all, and where its
// side turns out other than implied, its neighbours are checked in turn: every grid edge where
// the sign changes has values at both ends, so marching squares/cubes sees every crossing that
// dense sampling gives. Beside a sign change (a parent whose corners disagree) nothing is
// implied: tried there, the bound was wrong for about 3 % of the samples (docs/performance.md).
// The bound can fail in a thin cell whose faces carry values far apart (a lone section in a thin
// domain), settling a cube on the wrong side: so the same check also starts from the settled end
// of every grid edge whose ends differ in side, and floods through such a cube from the surface.
#pragma once
#include <vector>
#include "xsr/core/grid.h"
#include "xsr/interpolate/evaluator.h"
#include "xsr/partition/partition_domain.h"
#include "xsr/sections/sections.h"

namespace xsr {

constexpr double sampling_lipschitz_factor = 2.0;

// Fills `grid` (made by make_grid) with the field of `cells` (each cell's boundary and data,
// partition's cells in order): every sample (Sampling::dense) or the samples near the zero set
// and near every contour of `sections` (Sampling::sparse). eps as in evaluator.h. stats, if
// given, counts the points and pairs evaluated.
template <int D>
void sample_grid(const Partition<D>& partition, const std::vector<CellBoundary<D>>& cells,
                 const Sections<D>& sections, Grid<D>& grid, double eps, const Options& options,
                 EvaluateStats* stats = nullptr);

// Bytes the grid's storage is expected to need: dense, every block; sparse, an estimate from
// the contours' extent (checked against Options::max_memory_mib before anything is allocated).
template <int D>
double sampling_memory(const Box<D>& domain, const Sections<D>& sections, const Options& options);

}  // namespace xsr
