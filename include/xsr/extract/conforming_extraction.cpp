#include "xsr/extract/conforming_extraction.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <unordered_map>

#include "xsr/extract/marching_squares.h"
#include "xsr/interpolate/evaluate_grid.h"

namespace xsr {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
// A vertex's key: >= 0 a cell boundary vertex (its id in CellBoundaries); < 0 the grid sample
// -1 - key.
using Key = std::int64_t;
using DT2 = CGAL::Delaunay_triangulation_2<
    K, CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_with_info_2<Key, K>>>;

Key sample_key(std::int64_t index) { return -1 - index; }
std::int64_t sample_of(Key k) { return -1 - k; }

struct PairHash {
  std::size_t operator()(const std::pair<Key, Key>& p) const {
    return std::hash<Key>()(p.first) * 0x9e3779b97f4a7c15ull ^ std::hash<Key>()(p.second);
  }
};

// Grid samples that the triangulation of each cell takes: every sample of a stored block, the
// corners of the other blocks (their sign is all there is), each in its cell and at least
// `margin` from every hyperplane of the cell's faces (a sample on or next to a face would make
// needles beside the face's own points).
template <int D>
std::vector<std::vector<std::int64_t>> cell_samples(const Partition<D>& P, const Grid<D>& g, double margin) {
  std::vector<std::vector<std::int64_t>> out(P.cells.size());
  std::vector<std::vector<int>> planes(P.cells.size());
  for (std::size_t c = 0; c < P.cells.size(); ++c)
    for (const auto& f : P.cells[c].faces) planes[c].push_back(f.plane);
  const std::int64_t n = g.count();
  for (std::int64_t i = 0; i < n; ++i) {
    const typename Grid<D>::Index ijk = g.coords(i);
    if (g.slot[std::size_t(g.block_of(ijk))] < 0) {
      bool corner = true;
      for (int a = 0; a < D; ++a)
        corner = corner && (ijk[a] % Grid<D>::block_side == 0 || ijk[a] == g.size[a] - 1);
      if (!corner) continue;
    }
    const Vec<D> x = g.point(ijk);
    const int c = P.locate(x);
    bool clear = true;
    for (int p : planes[std::size_t(c)]) {
      const Hyperplane<D>& h = P.hyperplanes[std::size_t(p)];
      if (std::abs(h.signedDistance(x)) < margin * h.normal().norm()) { clear = false; break; }
    }
    if (clear) out[std::size_t(c)].push_back(i);
  }
  return out;
}

// One cell's output: its vertices by key and its simplices over them. A face point with value
// 0 is itself an output vertex (key {point, none}); any other crossing is a point on the simplex
// edge (key {inside end, outside end}), the same from every simplex around the edge and from
// both cells beside a face. The cells' pieces are joined by key, in cell order, so the result
// does not depend on the threads.
template <int D, std::size_t N>
struct Piece {
  static constexpr Key none = std::numeric_limits<Key>::min();   // no sample has this key
  std::vector<std::pair<Key, Key>> keys;
  std::vector<Vec<D>> V;
  std::vector<char> on_contour;
  std::vector<std::array<int, N>> simplices;
  std::unordered_map<std::pair<Key, Key>, int, PairHash> ids;
  int vertex(const std::pair<Key, Key>& k, const Vec<D>& x, bool contour) {
    auto it = ids.emplace(k, int(V.size()));
    if (it.second) { keys.push_back(k); V.push_back(x); on_contour.push_back(contour); }
    return it.first->second;
  }
};

template <int D, std::size_t N>
struct Joined {
  std::vector<Vec<D>> V;
  std::vector<char> on_contour;
  std::vector<std::array<int, N>> simplices;
};

template <int D, std::size_t N>
Joined<D, N> join(const std::vector<Piece<D, N>>& pieces) {
  Joined<D, N> out;
  std::unordered_map<std::pair<Key, Key>, int, PairHash> ids;
  for (const auto& p : pieces) {
    std::vector<int> global(p.V.size());
    for (std::size_t i = 0; i < p.V.size(); ++i) {
      auto it = ids.emplace(p.keys[i], int(out.V.size()));
      if (it.second) { out.V.push_back(p.V[i]); out.on_contour.push_back(p.on_contour[i]); }
      global[i] = it.first->second;
    }
    for (auto s : p.simplices) {
      for (int& v : s) v = global[std::size_t(v)];
      out.simplices.push_back(s);
    }
  }
  return out;
}

// Simplices with some vertex inside (value >= 0) and some outside: which samples among their
// vertices have a side only (±inf), to be evaluated.
template <int D, class Value>
void add_unknown(const std::array<Key, D + 1>& k, Value value, std::vector<std::int64_t>& need) {
  bool in = false, out = false;
  double v[D + 1];
  for (int i = 0; i <= D; ++i) {
    v[i] = value(k[std::size_t(i)]);
    (v[i] >= 0 ? in : out) = true;
  }
  if (!(in && out)) return;
  for (int i = 0; i <= D; ++i)
    if (std::isinf(v[i]) && k[std::size_t(i)] < 0) need.push_back(sample_of(k[std::size_t(i)]));
}

// Evaluates the samples `need` of cell c (those with a side only) into `extra`; returns how many.
// One thread per cell (the cells run in parallel); the OpenCL device one cell at a time.
template <int D>
std::int64_t evaluate_samples(const std::vector<CellBoundary<D>>& cells, int c, std::vector<std::int64_t>& need,
                              const Grid<D>& g, double eps, const Options& o,
                              std::unordered_map<std::int64_t, double>& extra, EvaluateStats& total, std::mutex& lock) {
  if (need.empty()) return 0;
  std::sort(need.begin(), need.end());
  need.erase(std::unique(need.begin(), need.end()), need.end());
  std::vector<CellBatch> batch(1);
  batch[0].cell = c;
  batch[0].points = need;
  Options one = o;
  one.threads = 1;
  one.progress = nullptr;
  EvaluateStats st;
  {
    std::unique_lock<std::mutex> device(lock, std::defer_lock);
    if (o.backend == Backend::opencl) device.lock();
    evaluate_points<D>(cells, batch, g, eps, one, &st);
  }
  for (std::size_t i = 0; i < need.size(); ++i) extra[need[i]] = batch[0].values[i];
  std::lock_guard<std::mutex> guard(lock);
  total.points += st.points;
  total.pairs += st.pairs;
  return std::int64_t(need.size());
}

// Whether the simplex's vertices are all face points on one hyperplane: a flat simplex that
// rounding leaves between near-coplanar (2D: near-collinear) points of a cell's face. It holds
// no volume; its pieces would cut the face apart from the neighbouring cell's, so it is skipped.
template <std::size_t N>
bool flat(const Key (&k)[N], const std::vector<std::vector<int>>& planes) {
  for (Key x : k)
    if (x < 0) return false;
  for (int p : planes[std::size_t(k[0])]) {
    bool all = true;
    for (std::size_t i = 1; i < N && all; ++i) {
      const auto& q = planes[std::size_t(k[i])];
      all = std::binary_search(q.begin(), q.end(), p);
    }
    if (all) return true;
  }
  return false;
}

// Drops the segments that occur in both directions (both cells beside a side produce the
// piece between two vertices on it) and those with a repeated vertex.
std::vector<std::array<int, 2>> cancel_opposite(const std::vector<std::array<int, 2>>& in) {
  std::map<std::array<int, 2>, int> net;   // by (low, high): +1 per low -> high, -1 per high -> low
  for (const auto& s : in)
    if (s[0] != s[1]) net[{std::min(s[0], s[1]), std::max(s[0], s[1])}] += s[0] < s[1] ? 1 : -1;
  std::vector<std::array<int, 2>> out;
  for (const auto& [e, n] : net)
    for (int r = 0; r < std::abs(n); ++r) out.push_back(n > 0 ? e : std::array<int, 2>{e[1], e[0]});
  return out;
}

// Connected components of simplices (by shared vertices) that hold no contour vertex: dropped
// unless kept; returns how many.
template <std::size_t N>
std::int64_t drop_unsupported(std::vector<std::array<int, N>>& S, const std::vector<char>& on_contour, bool keep) {
  std::vector<int> parent(on_contour.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[std::size_t(x)] != x) x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    return x;
  };
  for (const auto& s : S)
    for (std::size_t i = 1; i < N; ++i) parent[std::size_t(find(s[i]))] = find(s[0]);
  std::vector<char> supported(on_contour.size(), 0), used(on_contour.size(), 0);
  for (std::size_t v = 0; v < on_contour.size(); ++v)
    if (on_contour[v]) supported[std::size_t(find(int(v)))] = 1;
  std::int64_t dropped = 0;
  for (const auto& s : S) {
    const int r = find(s[0]);
    if (!supported[std::size_t(r)] && !used[std::size_t(r)]) { used[std::size_t(r)] = 1; ++dropped; }
  }
  if (!keep)
    S.erase(std::remove_if(S.begin(), S.end(), [&](const std::array<int, N>& s) { return !supported[std::size_t(find(s[0]))]; }),
            S.end());
  return dropped;
}

}  // namespace

MultiPolygon2 conforming_extraction_2(const Partition<2>& P, const CellBoundaries<2>& B, const BoundaryField<2>& field,
                                      const std::vector<CellBoundary<2>>& cells, const Grid<2>& g, double eps,
                                      const Options& o, bool keep_unsupported, const WarningCallback& warn,
                                      ConformingStats* stats_out, EvaluateStats* evaluate) {
  ConformingStats stats;
  // Only interval ends are on the zero set: a vertex where the sections' votes cancel (value 0
  // off the intervals) counts as just inside, so that the curve passes beside it, not through it
  // (several pieces through one point would touch).
  std::vector<double> value(field.f.data(), field.f.data() + field.f.size());
  for (std::size_t v = 0; v < value.size(); ++v)
    if (value[v] == 0.0 && !B.on_contour[v]) value[v] = std::numeric_limits<double>::min();
  const std::vector<std::vector<std::int64_t>> samples = cell_samples<2>(P, g, 0.25 * g.spacing);
  std::vector<Piece<2, 2>> pieces(P.cells.size());
  std::atomic<std::int64_t> evaluated{0};
  EvaluateStats eval_stats;
  std::mutex eval_lock;

  auto mesh_cell = [&](std::int64_t c) {
    std::set<int> own;
    for (const auto& s : B.cells[std::size_t(c)])
      for (int id : s) own.insert(id);
    std::vector<std::pair<K::Point_2, Key>> pts;
    for (int id : own) pts.emplace_back(K::Point_2(B.vertices[std::size_t(id)].x(), B.vertices[std::size_t(id)].y()), Key(id));
    for (std::int64_t i : samples[std::size_t(c)]) {
      const Vec<2> x = g.point(i);
      pts.emplace_back(K::Point_2(x.x(), x.y()), sample_key(i));
    }
    DT2 dt(pts.begin(), pts.end());
    if (dt.dimension() < 2) return;
    std::unordered_map<std::int64_t, double> extra;
    auto val = [&](Key k) {
      if (k >= 0) return value[std::size_t(k)];
      auto it = extra.find(sample_of(k));
      return it != extra.end() ? it->second : g.value(sample_of(k));
    };
    std::vector<std::int64_t> need;
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
      add_unknown<2>({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()}, val, need);
    evaluated += evaluate_samples<2>(cells, int(c), need, g, eps, o, extra, eval_stats, eval_lock);
    Piece<2, 2>& piece = pieces[std::size_t(c)];
    auto point = [&](Key k) { return k >= 0 ? B.vertices[std::size_t(k)] : g.point(sample_of(k)); };
    auto cross = [&](Key in, double vi, Key ot, double vo) {
      if (vi == 0.0) return piece.vertex({in, piece.none}, point(in), in >= 0 && B.on_contour[std::size_t(in)]);
      const double t = crossing_parameter(vi, vo, 0.0);
      return piece.vertex({in, ot}, point(in) + t * (point(ot) - point(in)), false);
    };
    // Marching triangles on a counter-clockwise face (a, b, c): one inside vertex a gives the
    // segment x_ab -> x_ac, one outside vertex a the segment x_ac -> x_ab (inside on the left).
    auto& mine = piece.simplices;
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
      Key k[3];
      double v[3];
      int n_in = 0;
      for (int i = 0; i < 3; ++i) {
        k[i] = f->vertex(i)->info();
        v[i] = val(k[i]);
        n_in += v[i] >= 0;
      }
      if (n_in == 0 || n_in == 3 || flat(k, B.planes)) continue;
      const bool lone_inside = n_in == 1;
      int a = 0;
      while ((v[a] >= 0) != lone_inside) ++a;
      const int b = (a + 1) % 3, cc = (a + 2) % 3;
      auto x = [&](int i, int j) { return v[i] >= 0 ? cross(k[i], v[i], k[j], v[j]) : cross(k[j], v[j], k[i], v[i]); };
      if (lone_inside) mine.push_back({x(a, b), x(a, cc)});
      else mine.push_back({x(a, cc), x(a, b)});
    }
  };
  parallel_for(std::int64_t(P.cells.size()), thread_count(o.threads), mesh_cell);

  Joined<2, 2> out = join(pieces);
  pieces.clear();
  std::vector<std::array<int, 2>> segments = cancel_opposite(out.simplices);
  stats.unsupported = drop_unsupported<2>(segments, out.on_contour, keep_unsupported);
  stats.evaluated = evaluated;
  if (stats.unsupported && !keep_unsupported)
    warn(std::to_string(stats.unsupported) + " component(s) of the reconstruction pass through no interval end: no "
         "section supports them; dropped (keep_unsupported keeps them)");
  // Chain the segments into rings: each vertex has one segment leaving it (several where rings
  // touch at a vertex: any pairing keeps them closed).
  std::unordered_map<int, std::vector<std::size_t>> leaving;
  for (std::size_t i = 0; i < segments.size(); ++i) leaving[segments[i][0]].push_back(i);
  std::vector<char> used(segments.size(), 0);
  std::vector<Points<2>> rings;
  std::size_t open = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    if (used[s]) continue;
    std::vector<int> ring;
    std::size_t cur = s;
    while (!used[cur]) {
      used[cur] = 1;
      ring.push_back(segments[cur][0]);
      auto& next = leaving[segments[cur][1]];
      std::size_t pick = segments.size();
      for (std::size_t j : next)
        if (!used[j]) { pick = j; break; }
      if (pick == segments.size()) break;
      cur = pick;
    }
    if (segments[cur][1] != segments[s][0]) ++open;   // the cells' pieces did not join here
    if (ring.size() < 3) continue;
    Points<2> R(Eigen::Index(ring.size()), 2);
    for (std::size_t i = 0; i < ring.size(); ++i) R.row(Eigen::Index(i)) = out.V[std::size_t(ring[i])].transpose();
    rings.push_back(R);
  }
  if (open)
    warn(std::to_string(open) + " piece(s) of the extracted curve did not close and were closed by a straight edge; "
         "the curve may cross a line there (--extraction grid avoids it)");
  if (evaluate) {
    evaluate->points += eval_stats.points;
    evaluate->pairs += eval_stats.pairs;
  }
  if (stats_out) *stats_out = stats;
  return polygons_from_rings(rings, warn);
}

}  // namespace xsr
