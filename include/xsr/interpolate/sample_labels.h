// Several labels on one grid (materials, docs/method.md): one field per label, each built from
// its own region exactly as a single-label field and sampled where it changes sign
// (sample_grid), and the label of every sample: the label whose field is largest there.
//
// The field of the outside (label 0) is minus the field of the occupied region (where some label
// is), so that inside the occupied region the outside never wins where two materials meet. A
// sample's label is decided from what sparse sampling knows (a value, or only a side: a field
// settled negative there cannot be the largest where another field is >= 0); where that does not
// decide it, the undecided fields are evaluated there. Every grid edge of the Kuhn triangulation
// (sample to sample + e, e in {0,1}^D) whose ends have different labels a and b then has F_a
// and F_b evaluated at both ends, for marching_simplices.
#pragma once
#include <cstdint>
#include <vector>
#include "xsr/core/grid.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/reconstruct.h"
#include "xsr/sections/label_regions.h"

namespace xsr {

template <int D>
struct LabelGrid {
  std::vector<int> labels;          // 0 first, then the labels used, increasing (at most 255 in all)
  std::vector<Grid<D>> fields;      // per label its field (>= 0 in its region; fields[0]: the outside)
  std::vector<std::uint8_t> label;  // per sample (x fastest, Grid::index): its label's index in `labels`
};

// Calls f(lo) for every cube (min corner lo, corners lo + {0,1}^D; lo from -1 to size - 1 on
// each axis, samples beyond the grid being the outside, label 0) that may hold two labels: every
// cube except those in blocks where it and its neighbours hold one label throughout.
template <int D, class F>
void for_each_mixed_cube(const LabelGrid<D>& lg, F f);

// The field of every label of `regions` over `grid` (made by make_grid; each field is a copy of it
// filled as sample_grid does), and every sample's label. partition and boundaries as for the
// single-label field (the face meshes hold every contour of every label); eps as in evaluator.h.
// Warnings (from boundary_field, per label) go to warn; stats adds every evaluation.
template <int D>
LabelGrid<D> sample_labels(const Partition<D>& partition, const CellBoundaries<D>& boundaries,
                           const LabelRegions<D>& regions, const Grid<D>& grid, double eps, const Options& options,
                           const WarningCallback& warn, EvaluateStats* stats = nullptr);

// The boundaries with on_contour and contour_normal of the contours of `region` (the sections of
// one label's region, label_regions) instead of every contour: a vertex lies on them within tol,
// and its normal points into the region.
template <int D>
CellBoundaries<D> mark_region_contours(const Partition<D>& partition, const CellBoundaries<D>& boundaries,
                                       const Sections<D>& region, double tol);

}  // namespace xsr

template <int D, class F>
void xsr::for_each_mixed_cube(const LabelGrid<D>& lg, F f) {
  using Index = typename Grid<D>::Index;
  const Grid<D>& g = lg.fields[0];
  const Index nb = g.blocks();
  constexpr int side = Grid<D>::block_side;
  // Per block: the label all its samples share, or -1.
  std::vector<int> uniform(std::size_t(g.block_count()));
  for (std::int64_t b = 0; b < g.block_count(); ++b) {
    Index first, last, p;
    std::int64_t r = b;
    for (int a = 0; a < D; ++a) {
      first[a] = int(r % nb[a]) * side;
      r /= nb[a];
      last[a] = std::min(first[a] + side, g.size[a]) - 1;
    }
    int label = lg.label[std::size_t(g.index(first))];
    p = first;
    while (label >= 0) {
      if (lg.label[std::size_t(g.index(p))] != label) label = -1;
      int a = 0;
      for (; a < D; ++a) {
        if (++p[a] <= last[a]) break;
        p[a] = first[a];
      }
      if (a == D) break;
    }
    uniform[std::size_t(b)] = label;
  }
  for (std::int64_t b = 0; b < g.block_count(); ++b) {
    Index bi, lo_first, lo_last;
    std::int64_t r = b;
    for (int a = 0; a < D; ++a) {
      bi[a] = int(r % nb[a]);
      r /= nb[a];
      lo_first[a] = bi[a] == 0 ? -1 : bi[a] * side;
      lo_last[a] = std::min(bi[a] * side + side, g.size[a]) - 1;
    }
    const int label = uniform[std::size_t(b)];
    bool quiet = label >= 0;
    for (int e = 1; e < (1 << D) && quiet; ++e) {
      std::int64_t n = 0;
      bool beyond = false;
      for (int a = D - 1; a >= 0; --a) {
        const int c = bi[a] + ((e >> a) & 1);
        beyond = beyond || c >= nb[a];
        n = n * nb[a] + std::min(c, nb[a] - 1);
      }
      quiet = beyond ? label == 0 : uniform[std::size_t(n)] == label;
    }
    for (int a = 0; a < D && quiet; ++a) quiet = label == 0 || (bi[a] > 0 && lo_last[a] < g.size[a] - 1);
    if (quiet) continue;
    Index lo = lo_first;
    while (true) {
      f(lo);
      int a = 0;
      for (; a < D; ++a) {
        if (++lo[a] <= lo_last[a]) break;
        lo[a] = lo_first[a];
      }
      if (a == D) break;
    }
  }
}
