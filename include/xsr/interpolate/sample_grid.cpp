#include "xsr/interpolate/sample_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "xsr/core/error.h"
#include "xsr/interpolate/evaluate_grid.h"

namespace xsr {
namespace {

template <int D> using Index = typename Grid<D>::Index;
constexpr double inf = std::numeric_limits<double>::infinity();

// The field's largest slope on the face meshes (see sample_grid.h). Corner copies are left out:
// a copy's gradient holds only in its triangle's corner, where it makes the field vanish along a
// contour edge, and the field follows their mean weighted by the triangles' shares, close to
// the vertex's own gradient; in a wide triangle at a sharp contour corner a copy's own gradient
// was measured up to 2.7 times larger.
template <int D>
double data_slope(const std::vector<CellBoundary<D>>& cells) {
  double L = 0.0;
  for (const auto& c : cells) {
    for (int i = 0; i < primary_rows<D>(c); ++i) L = std::max(L, c.G.row(i).norm());
    for (int s = 0; s < c.F.rows(); ++s)
      for (int j = 0; j < D; ++j) {
        const int a = c.F(s, j), b = c.F(s, (j + 1) % D);
        const double len = (c.V.row(a) - c.V.row(b)).norm();
        if (len > 0.0) L = std::max(L, std::abs(c.f[a] - c.f[b]) / len);
      }
  }
  return std::isfinite(L) ? L : inf;
}

// Calls f(p) for every p with lo <= p <= hi (componentwise).
template <int D, class F>
void for_each_in_box(const Index<D>& lo, const Index<D>& hi, F f) {
  Index<D> p = lo;
  while (true) {
    f(p);
    int a = 0;
    for (; a < D; ++a) {
      if (++p[a] <= hi[a]) break;
      p[a] = lo[a];
    }
    if (a == D) return;
  }
}

// Calls f(r) for each sample r next to p along an axis (2 D of them, fewer at the border).
template <int D, class F>
void for_each_neighbour(const Grid<D>& g, const Index<D>& p, F f) {
  for (int a = 0; a < D; ++a)
    for (int d = -1; d <= 1; d += 2) {
      Index<D> r = p;
      r[a] += d;
      if (r[a] >= 0 && r[a] < g.size[a]) f(r);
    }
}

// Cubes of side s (min corners at multiples of s) that contours pass through, as sorted keys.
template <int D>
struct ContourCubes {
  std::vector<std::int64_t> keys[4];   // sides 1, 2, 4, 8
  Index<D> n;                          // samples per axis
  static int level(int side) { return side == 1 ? 0 : side == 2 ? 1 : side == 4 ? 2 : 3; }
  std::int64_t key(const Index<D>& lo, int side) const {
    std::int64_t k = 0;
    for (int a = D - 1; a >= 0; --a) k = k * (std::int64_t(n[a]) / side + 2) + lo[a] / side;
    return k;
  }
  bool contains(const Index<D>& lo, int side) const {
    const auto& v = keys[level(side)];
    return std::binary_search(v.begin(), v.end(), key(lo, side));
  }
};

// Every point of a contour (3D: its closed polygon's edges; 2D: the interval's two ends) lies
// within a quarter spacing of a sample taken every quarter spacing along it; each sample marks
// the unit cubes whose box, grown by a quarter spacing, holds it.
template <int D>
ContourCubes<D> contour_cubes(const Sections<D>& S, const Grid<D>& g) {
  ContourCubes<D> out;
  out.n = g.size;
  std::vector<std::int64_t>& unit = out.keys[0];
  auto mark = [&](const Vec<D>& q) {
    const Vec<D> t = (q - g.origin) / g.spacing;
    Index<D> lo, hi;
    for (int a = 0; a < D; ++a) {
      if (!std::isfinite(t[a])) return;
      // Clamped before the conversion: a point far outside the grid must not overflow an int.
      lo[a] = int(std::clamp(std::ceil(t[a] - 1.25), 0.0, double(g.size[a])));
      hi[a] = int(std::clamp(std::floor(t[a] + 0.25), -1.0, double(g.size[a] - 2)));
      if (lo[a] > hi[a]) return;
    }
    for_each_in_box<D>(lo, hi, [&](const Index<D>& c) { unit.push_back(out.key(c, 1)); });
  };
  for (const auto& sec : S.sections)
    for (const auto& P : sec.contours) {
      const int m = int(P.rows());
      for (int i = 0; i < m; ++i) {   // 2D: each end as a zero-length edge; 3D: the closed polygon's edges
        const Vec<D> a = P.row(i).transpose();
        const Vec<D> b = D == 2 ? a : Vec<D>(P.row((i + 1) % m).transpose());
        const int steps = int(std::min(1e7, std::ceil((b - a).norm() / (0.25 * g.spacing)))) + 1;
        for (int k = 0; k <= steps; ++k) mark(a + (b - a) * (double(k) / steps));
      }
    }
  for (int l = 0; l < 4; ++l) {
    const int side = 1 << l;
    if (l > 0)
      for (std::int64_t k : out.keys[0]) {
        Index<D> c;
        std::int64_t r = k;
        for (int a = 0; a < D; ++a) {
          const std::int64_t w = std::int64_t(out.n[a]) + 2;
          c[a] = int(r % w);
          r /= w;
        }
        out.keys[l].push_back(out.key((c / side) * side, side));
      }
    std::sort(out.keys[l].begin(), out.keys[l].end());
    out.keys[l].erase(std::unique(out.keys[l].begin(), out.keys[l].end()), out.keys[l].end());
  }
  return out;
}

// The corner `c` (bits: +side along axis a) of the cube at lo, clamped to the grid.
template <int D>
Index<D> corner(const Grid<D>& g, const Index<D>& lo, int side, int c) {
  Index<D> p;
  for (int a = 0; a < D; ++a) p[a] = std::min(lo[a] + ((c >> a) & 1) * side, g.size[a] - 1);
  return p;
}

template <int D>
struct Sampler {
  const Partition<D>& P;
  const std::vector<CellBoundary<D>>& cells;
  Grid<D>& g;
  double eps;
  const Options& o;
  EvaluateStats* stats;
  Index<D> nb;                  // blocks per axis
  std::vector<double> coarse;   // values at the blocks' corners (see coarse_index)

  // The samples at multiples of 8 and the last sample of each axis, numbered; -1 for others.
  std::int64_t coarse_index(const Index<D>& p) const {
    std::int64_t k = 0;
    for (int a = D - 1; a >= 0; --a) {
      const int c = p[a] % 8 == 0 ? p[a] / 8 : p[a] == g.size[a] - 1 ? nb[a] : -1;
      if (c < 0) return -1;
      k = k * (std::int64_t(nb[a]) + 1) + c;
    }
    return k;
  }
  // The sample numbered k by coarse_index; false for numbers no sample has (an axis whose last
  // sample is a multiple of 8 numbers it once).
  bool coarse_point(std::int64_t k, Index<D>& p) const {
    std::int64_t r = k;
    for (int a = 0; a < D; ++a) {
      const int c = int(r % (std::int64_t(nb[a]) + 1));
      r /= std::int64_t(nb[a]) + 1;
      p[a] = c == nb[a] ? g.size[a] - 1 : c * 8;
    }
    return coarse_index(p) == k;
  }
  // The first sample of block b.
  Index<D> block_first(std::int64_t b) const {
    Index<D> lo;
    for (int a = 0; a < D; ++a) {
      lo[a] = int(b % nb[a]) * 8;
      b /= nb[a];
    }
    return lo;
  }
  double value(const Index<D>& p) const {
    const std::int64_t k = coarse_index(p);
    return k >= 0 ? coarse[std::size_t(k)] : g.value(p);
  }

  // Adds sample p to `need` if only its side is known, storing its block (within
  // max_memory_mib) and marking it NaN meanwhile, so that a sample is listed once without a
  // sort: every listed sample is evaluated before any value is read again.
  void claim(const Index<D>& p, std::vector<std::int64_t>& need) {
    if (!std::isinf(value(p))) return;
    store_block(p);
    g.set(p, std::nan(""));
    need.push_back(g.index(p));
  }
  // Stores p's block if it is not yet, within max_memory_mib.
  void store_block(const Index<D>& p) {
    const std::int64_t b = g.block_of(p);
    if (g.slot[std::size_t(b)] >= 0) return;
    if (double(g.stored_blocks() + 1) * Grid<D>::block_samples * sizeof(double) > o.max_memory_mib * double(1 << 20)) {
      std::ostringstream m;
      m << "the sparse grid of resolution " << o.resolution << " needs over " << o.max_memory_mib
        << " MiB (max_memory_mib); lower the resolution or raise the limit";
      throw InputError("", "resolution", m.str());
    }
    g.store(b);
    // The blocks' corners in it (its first sample, and the last of an axis that ends in it) were
    // evaluated first, into `coarse`: they go in with it, however late it is stored.
    const Index<D> lo = block_first(b);
    for (int c = 0; c < (1 << D); ++c) {
      Index<D> q = lo;
      bool in_block = true;
      for (int a = 0; a < D && in_block; ++a)
        if ((c >> a) & 1) {
          q[a] = g.size[a] - 1;
          in_block = q[a] > lo[a] && q[a] < lo[a] + 8;
        }
      const std::int64_t k = in_block ? coarse_index(q) : -1;
      if (k >= 0) g.set(q, coarse[std::size_t(k)]);
    }
  }
  // The unit cube at lo, refined: each corner whose side a corner q of the cube's parent (side
  // 2, all of whose corners agree in sign) implies -- |F(q)| > L |p - q|, the bound that settles
  // cubes -- keeps that side unevaluated and is listed in `implied`; the others are claimed.
  void claim_unit_cube(const Index<D>& lo, double L, std::vector<std::int64_t>& need,
                       std::vector<std::int64_t>& implied) {
    constexpr int corners = 1 << D;
    Index<D> parent, q[corners];
    for (int a = 0; a < D; ++a) parent[a] = lo[a] / 2 * 2;
    double v[corners];
    int inside = 0;
    bool agree = true;
    for (int c = 0; c < corners; ++c) {
      q[c] = corner<D>(g, parent, 2, c);
      v[c] = value(q[c]);
      agree = agree && !std::isnan(v[c]);
      inside += v[c] >= 0.0;
    }
    agree = agree && (inside == 0 || inside == corners);
    for (int c = 0; c < corners; ++c) {
      const Index<D> p = corner<D>(g, lo, 1, c);
      if (!std::isinf(value(p))) continue;
      bool known = false;
      for (int k = 0; k < corners && agree && !known; ++k)
        known = std::abs(v[k]) > L * g.spacing * (p - q[k]).template cast<double>().norm();
      if (!known) {
        claim(p, need);
        continue;
      }
      const std::int8_t side = inside ? 1 : -1;
      const std::int64_t b = g.block_of(p);
      if (g.slot[std::size_t(b)] >= 0 || g.sign[std::size_t(b)] != side) {
        store_block(p);
        g.set(p, side * inf);
      }
      implied.push_back(g.index(p));
    }
  }

  // Evaluates the given samples (grid indices, no duplicates); `store` puts them into the grid.
  std::vector<CellBatch> evaluate(const std::vector<std::int64_t>& points, bool store) {
    if (points.empty()) return {};
    std::vector<CellBatch> batches = batch_points<D>(P, g, points, o.threads);
    evaluate_points<D>(cells, batches, g, eps, o, stats);
    if (store)
      for (const auto& b : batches)
        for (std::size_t k = 0; k < b.points.size(); ++k) g.set(b.points[k], b.values[k]);
    return batches;
  }
};

}  // namespace

template <int D>
double sampling_memory(const Box<D>& domain, const Sections<D>& S, const Options& o) {
  const Vec<D> sz = domain.sizes();
  const double h = sz.maxCoeff() / double(o.resolution - 1);
  double samples = 1.0, blocks = 1.0;
  for (int a = 0; a < D; ++a) {
    const double n = std::floor(sz[a] / h + 1e-9) + 1.0;
    samples *= n;
    blocks *= std::ceil(n / 8.0);
  }
  if (o.sampling == Sampling::dense)
    return samples * (8.0 + 20.0) + blocks * 5.0;   // values; batching (index, value, cell); block tables
  // The surface lies inside the contours' box: at most its boundary's measure (a convex shape's
  // area is below its box's; 2x for folds), three layers of blocks deep.
  const Box<D> box = default_domain(S, 1.0);
  const Vec<D> b = box.sizes() / (8.0 * h);
  double boundary = 0.0;
  for (int a = 0; a < D; ++a) {
    double face = 1.0;
    for (int c = 0; c < D; ++c)
      if (c != a) face *= std::ceil(b[c]) + 1.0;
    boundary += 2.0 * face;
  }
  const double band_blocks = std::min(blocks, 2.0 * 3.0 * boundary);
  const double block_bytes = std::pow(8.0, D) * (8.0 + 20.0);   // values + the refinement's lists
  return band_blocks * block_bytes + blocks * (5.0 + 8.0);   // + block tables and the blocks' corners
}

template <int D>
void sample_grid(const Partition<D>& P, const std::vector<CellBoundary<D>>& cells, const Sections<D>& S, Grid<D>& g,
                 double eps, const Options& o, EvaluateStats* stats) {
  g.clear();
  Options quiet = o;   // the sampler reports progress itself, level by level
  quiet.progress = nullptr;
  if (o.sampling == Sampling::dense) {
    g.store_all(std::nan(""));
    std::vector<CellBatch> batches = batch_points<D>(P, g, {}, o.threads);
    evaluate_points<D>(cells, batches, g, eps, o, stats);
    for (const auto& b : batches)
      for (std::size_t k = 0; k < b.points.size(); ++k) g.set(b.points[k], b.values[k]);
    return;
  }
  Sampler<D> run{P, cells, g, eps, quiet, stats, g.blocks(), {}};

  const double L = sampling_lipschitz_factor * data_slope<D>(cells);
  const ContourCubes<D> marked = contour_cubes<D>(S, g);
  constexpr int corners = 1 << D;

  // Cubes of side 8: one per block, min corner at the block's first sample.
  std::vector<Index<D>> cubes;
  for (std::int64_t b = 0; b < g.block_count(); ++b) {
    const Index<D> lo = run.block_first(b);
    if ((lo.array() < g.size.array() - 1).all()) cubes.push_back(lo);
  }

  struct Settled { Index<D> lo; int side; std::int8_t sign; };
  std::vector<Settled> settled;
  std::vector<std::int64_t> implied;   // samples of refined unit cubes that keep a side only
  // The blocks' corners, kept apart so that a block far from the surface stores nothing.
  {
    std::int64_t n = 1;
    for (int a = 0; a < D; ++a) n *= std::int64_t(run.nb[a]) + 1;
    run.coarse.assign(std::size_t(n), std::nan(""));
    std::vector<std::int64_t> points;
    Index<D> p;
    for (std::int64_t k = 0; k < n; ++k)
      if (run.coarse_point(k, p)) points.push_back(g.index(p));
    for (const auto& b : run.evaluate(points, false))
      for (std::size_t k = 0; k < b.points.size(); ++k)
        run.coarse[std::size_t(run.coarse_index(g.coords(b.points[k])))] = b.values[k];
    // A block left unstored has the sign of its first sample.
    for (std::int64_t b = 0; b < g.block_count(); ++b) g.sign[std::size_t(b)] = run.value(run.block_first(b)) >= 0.0 ? 1 : -1;
  }

  for (int side = 8; side >= 1; side /= 2) {
    // Evaluate the corners not known yet.
    std::vector<std::int64_t> need;
    for (const auto& lo : cubes)
      if (side == 1 && !marked.contains(lo, 1))
        run.claim_unit_cube(lo, L, need, implied);
      else
        for (int c = 0; c < corners; ++c) run.claim(corner<D>(g, lo, side, c), need);
    run.evaluate(need, true);
    if (o.progress) o.progress("interpolation", side == 8 ? 0.25 : side == 4 ? 0.5 : side == 2 ? 0.75 : 1.0);
    if (side == 1) break;   // every corner of a refined unit cube is evaluated or implied
    // Decide each cube: settle it, refine it (its corners agree in sign) or refine it (they
    // disagree, or one has no value).
    enum : char { settle, refine_near, refine_mixed };
    std::vector<char> refine(cubes.size());
    const double reach = L * 0.5 * std::sqrt(double(D)) * side * g.spacing;
    parallel_for(std::int64_t(cubes.size()), thread_count(o.threads), [&](std::int64_t i) {
      const Index<D>& lo = cubes[std::size_t(i)];
      double lowest = inf;
      int inside = 0;
      bool nan = false;
      for (int c = 0; c < corners; ++c) {
        const double v = run.value(corner<D>(g, lo, side, c));
        nan = nan || std::isnan(v);
        inside += v >= 0.0;
        lowest = std::min(lowest, std::abs(v));
      }
      refine[std::size_t(i)] = nan || (inside != 0 && inside != corners)             ? refine_mixed
                               : !(lowest > reach) || marked.contains(lo, side) ? refine_near
                                                                                : settle;
    });
    std::vector<Index<D>> next;
    for (std::size_t i = 0; i < cubes.size(); ++i) {
      const Index<D>& lo = cubes[i];
      if (refine[i] == settle) {
        settled.push_back({lo, side, std::int8_t(run.value(lo) >= 0.0 ? 1 : -1)});
        continue;
      }
      // Child c shares corner c with its parent, and every point of the child lies within the
      // child's diagonal (= the parent's half diagonal) of it: a value there beyond `reach`
      // settles the child before any of its other corners is evaluated -- but only where the
      // parent's corners agree in sign: beside a sign change the field was measured to climb
      // up to 9 times faster than the data's slope (docs/performance.md).
      const int half = side / 2;
      for (int c = 0; c < corners; ++c) {
        Index<D> child;
        bool ok = true;
        for (int a = 0; a < D; ++a) {
          child[a] = lo[a] + ((c >> a) & 1) * half;
          ok = ok && child[a] < g.size[a] - 1;
        }
        if (!ok) continue;
        const double v = run.value(corner<D>(g, lo, side, c));
        if (refine[i] == refine_near && std::abs(v) > reach && !marked.contains(child, half))
          settled.push_back({child, half, std::int8_t(v >= 0.0 ? 1 : -1)});
        else
          next.push_back(child);
      }
    }
    cubes.swap(next);
  }

  // Samples of stored blocks that no cube evaluated take the sign of the settled cube they lie in.
  for (const Settled& s : settled) {
    Index<D> lo = s.lo, hi;
    for (int a = 0; a < D; ++a) hi[a] = std::min(lo[a] + s.side, g.size[a] - 1);
    bool touches_stored = false;   // most settled cubes lie in blocks that store nothing
    for (int c = 0; c < corners && !touches_stored; ++c) touches_stored = g.slot[std::size_t(g.block_of(corner<D>(g, lo, s.side, c)))] >= 0;
    if (!touches_stored) continue;
    for_each_in_box<D>(lo, hi, [&](const Index<D>& p) {
      const std::int32_t slot = g.slot[std::size_t(g.block_of(p))];
      if (slot < 0) return;
      double& v = g.values[std::size_t(slot) * Grid<D>::block_samples + std::size_t(Grid<D>::local(p))];
      if (std::isinf(v)) v = s.sign * inf;
    });
  }

  // An implied sample beside a sample of the other side is evaluated after all, so that both
  // ends of every grid edge where the sign changes have values; where that finds the bound
  // wrong (the sample's side changes), its implied neighbours are checked in turn.
  auto beside_other_side = [&](const Index<D>& p, double v) {
    bool other = false;
    for_each_neighbour<D>(g, p, [&](const Index<D>& r) { other = other || (g.value(r) >= 0.0) != (v >= 0.0); });
    return other;
  };
  std::vector<std::int64_t> check = std::move(implied);
  // A settled cube's side rests on the slope bound L, which the field can exceed where a thin
  // cell's faces carry values far apart (a lone section's plane, inside its contour, a tenth of
  // the contours' size from the domain's side). Settled on the wrong side, such a cube borders
  // samples of the other side where the surface leaves it, evaluated or settled themselves: the
  // settled samples of every grid edge whose ends differ in side are checked as well, and the
  // check floods through a cube as far as its side turns out wrong. settled_ends(b, f) calls f(q)
  // for the settled end q of each such edge that starts at a sample of block b (an unstored block
  // holds one side: only its edges out of its upper faces can change it).
  auto settled_ends = [&](std::int64_t b, auto f) {
    auto edge = [&](const Index<D>& p, const Index<D>& r) {
      const double v = g.value(p), w = g.value(r);
      if (std::isnan(v) || std::isnan(w) || (v >= 0.0) == (w >= 0.0)) return;
      if (std::isinf(v)) f(p);
      if (std::isinf(w)) f(r);
    };
    const Index<D> lo = run.block_first(b);
    Index<D> hi;
    for (int a = 0; a < D; ++a) hi[a] = std::min(lo[a] + 7, g.size[a] - 1);
    const bool stored = g.slot[std::size_t(b)] >= 0;
    for (int a = 0; a < D; ++a) {
      if (!stored) {
        if (hi[a] + 1 >= g.size[a]) continue;
        Index<D> next = lo;
        next[a] = hi[a] + 1;
        const std::int64_t nbr = g.block_of(next);
        if (g.slot[std::size_t(nbr)] < 0 && g.sign[std::size_t(nbr)] == g.sign[std::size_t(b)]) continue;
      }
      Index<D> from = lo;
      if (!stored) from[a] = hi[a];
      for_each_in_box<D>(from, hi, [&](const Index<D>& p) {
        if (p[a] + 1 >= g.size[a]) return;
        Index<D> r = p;
        ++r[a];
        edge(p, r);
      });
    }
  };
  {
    std::vector<char> found(std::size_t(g.block_count()), 0);   // almost always none: scan in parallel first
    parallel_for(g.block_count(), thread_count(o.threads), [&](std::int64_t b) {
      settled_ends(b, [&](const Index<D>&) { found[std::size_t(b)] = 1; });
    });
    for (std::int64_t b = 0; b < g.block_count(); ++b)
      if (found[std::size_t(b)]) settled_ends(b, [&](const Index<D>& q) { check.push_back(g.index(q)); });
  }
  while (!check.empty()) {
    std::vector<std::int64_t> need;
    std::vector<std::int8_t> was;
    for (std::int64_t i : check) {
      const Index<D> p = g.coords(i);
      const double v = g.value(p);
      if (std::isinf(v) && beside_other_side(p, v)) {
        run.claim(p, need);
        was.push_back(v > 0 ? 1 : -1);
      }
    }
    if (need.empty()) break;
    run.evaluate(need, true);
    check.clear();
    for (std::size_t k = 0; k < need.size(); ++k) {
      const Index<D> p = g.coords(need[k]);
      if ((g.value(p) >= 0.0) == (was[k] > 0)) continue;
      for_each_neighbour<D>(g, p, [&](const Index<D>& r) { check.push_back(g.index(r)); });
    }
  }
}

template double sampling_memory<2>(const Box<2>&, const Sections<2>&, const Options&);
template double sampling_memory<3>(const Box<3>&, const Sections<3>&, const Options&);
template void sample_grid<2>(const Partition<2>&, const std::vector<CellBoundary<2>>&, const Sections<2>&, Grid<2>&,
                             double, const Options&, EvaluateStats*);
template void sample_grid<3>(const Partition<3>&, const std::vector<CellBoundary<3>>&, const Sections<3>&, Grid<3>&,
                             double, const Options&, EvaluateStats*);

}  // namespace xsr
