// Cubic Hermite interpolation across a cell along one direction (docs/method.md).
//
// Every cell gets a direction d: the normal of its faces on cutting hyperplanes where they are
// parallel (a stack), else their principal direction weighted by area. The line through x
// along d leaves the (convex) cell at p0 = x - t0 d and p1 = x + t1 d. The face data there --
// F_k, and the slope m_k = d . g, each blended over the face simplex that holds p_k as Hermite
// mean-value interpolation blends it on the boundary -- give F(x) as the cubic in t that takes
// F_0, m_0 at p0 and F_1, m_1 at p1. On a face it is that face's data, as the mean-value
// interpolant is, so neighbouring cells meet continuously whatever their directions; it
// reproduces affine functions, and a field that is a cubic along d wherever the faces hold it
// exactly. Only the two faces below and above x count, not every face of the cell: between two
// planes the value comes from the contours right above and below, and a point costs two
// lookups instead of a sum over the cell's boundary.
#pragma once
#include <cstdint>
#include <vector>
#include "xsr/interpolate/hermite_mvc.h"
#include "xsr/partition/partition_domain.h"

namespace xsr {

// Per cell of the partition, a unit direction: the normal shared by all of its faces on cutting
// hyperplanes (parallel within 1e-9 rad: a stack's cell), else the principal direction of their
// normals weighted by the faces' areas (lengths in 2D), the eigenvector of sum(area n n^T) with
// the largest eigenvalue: the way the cutting faces mostly face, so that lines along it mostly
// run from one of them to another. 0 for a cell with no face on a cutting hyperplane.
template <int D>
std::vector<Vec<D>> across_directions(const Partition<D>& partition);

// Sets every cell's `across` from across_directions (cells[c] is partition cell c).
template <int D>
void assign_across_directions(const Partition<D>& partition, std::vector<CellBoundary<D>>& cells);

// Whether a cell's points go across (Interpolation::across and a direction), and how many
// boundary simplices each of them reads: two across, all of them otherwise.
template <int D>
bool goes_across(const CellBoundary<D>& cell, Interpolation how) {
  return how == Interpolation::across && !cell.across.isZero();
}
template <int D>
std::int64_t simplices_read(const CellBoundary<D>& cell, Interpolation how) {
  return goes_across<D>(cell, how) ? 2 : std::int64_t(cell.F.rows());
}

// A cell's boundary seen along its direction d: the simplices facing -d (sheet 0) and +d
// (sheet 1), projected onto the hyperplane normal to d and bucketed, so that the simplex below
// or above a point is found in a few tests. Simplices parallel to d (such as the domain's sides
// along a stack) are in neither sheet.
template <int D>
struct AcrossTables {
  Vec<D> d;                                       // the cell's direction, unit length
  Eigen::Matrix<double, D - 1, D> basis;          // rows: orthonormal, normal to d
  Eigen::Matrix<double, D - 1, 1> lo;             // the buckets' corner, in basis coordinates
  Eigen::Matrix<int, D - 1, 1> count;             // buckets per axis
  double size = 1.0;                              // a bucket's side
  std::vector<Eigen::Matrix<double, D - 1, 1>> projected;  // #V vertices in basis coordinates
  std::vector<int> start[2], simplices[2];        // per sheet: bucket b holds simplices[start[b] .. start[b+1])
};

template <int D>
AcrossTables<D> across_tables(const CellBoundary<D>& cell);

// F(x) for x in the cell; cell.across must be non-zero.
template <int D>
double hermite_across(const CellBoundary<D>& cell, const AcrossTables<D>& tables, const Vec<D>& x);

}  // namespace xsr
