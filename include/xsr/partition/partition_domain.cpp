#include "xsr/partition/partition_domain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"

namespace xsr {

std::vector<int> common_planes(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> r;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(r));
  return r;
}

void add_plane(std::vector<int>& planes, int p) {
  auto it = std::lower_bound(planes.begin(), planes.end(), p);
  if (it == planes.end() || *it != p) planes.insert(it, p);
}


namespace {

template <int D>
using FaceT = typename Partition<D>::Face;

// Orders the points of a convex (D-1)-polytope lying on a hyperplane so that they run
// counter-clockwise seen from the side `outward` points to (D = 2: the edge with the cell on its
// left, the cell lying opposite to `outward`).
template <int D>
std::vector<int> order_face(const std::vector<int>& ids, const std::vector<Vec<D>>& X, const Vec<D>& outward);

template <>
std::vector<int> order_face<2>(const std::vector<int>& ids, const std::vector<Vec<2>>& X, const Vec<2>& outward) {
  // cell on the left of a->b means the inward normal -outward is the left normal of b - a
  const Vec<2> dir(-outward.y(), outward.x());
  std::vector<int> r = ids;
  if ((X[r[1]] - X[r[0]]).dot(dir) < 0) std::swap(r[0], r[1]);
  return r;
}

template <>
std::vector<int> order_face<3>(const std::vector<int>& ids, const std::vector<Vec<3>>& X, const Vec<3>& outward) {
  Vec<3> c = Vec<3>::Zero();
  for (int i : ids) c += X[i];
  c /= double(ids.size());
  Vec<3> u, v;
  plane_frame(outward.normalized(), u, v);
  std::vector<std::pair<double, int>> a;
  for (int i : ids) a.push_back({std::atan2((X[i] - c).dot(v), (X[i] - c).dot(u)), i});
  std::sort(a.begin(), a.end());
  std::vector<int> r;
  for (auto& p : a) r.push_back(p.second);
  return r;
}

template <int D>
void initial_box(Partition<D>& P) {
  const Box<D>& b = P.domain;
  for (int a = 0; a < D; ++a) {
    P.hyperplanes.push_back(Hyperplane<D>(-Vec<D>::Unit(a), b.min()));
    P.hyperplanes.push_back(Hyperplane<D>(Vec<D>::Unit(a), b.max()));
  }
  for (int m = 0; m < (1 << D); ++m) {
    Vec<D> x;
    std::vector<int> planes;
    for (int a = 0; a < D; ++a) {
      const bool hi = (m >> a) & 1;
      x[a] = hi ? b.max()[a] : b.min()[a];
      planes.push_back(2 * a + (hi ? 1 : 0));
    }
    std::sort(planes.begin(), planes.end());
    P.vertices.push_back(x);
    P.vertex_planes.push_back(planes);
  }
  typename Partition<D>::Cell cell;
  for (int a = 0; a < D; ++a)
    for (int hi = 0; hi < 2; ++hi) {
      std::vector<int> ids;
      for (int m = 0; m < (1 << D); ++m)
        if (((m >> a) & 1) == hi) ids.push_back(m);
      FaceT<D> f;
      f.plane = 2 * a + hi;
      f.vertices = order_face<D>(ids, P.vertices, P.hyperplanes[f.plane].normal());
      cell.faces.push_back(f);
    }
  P.cells.push_back(cell);
}

template <int D>
struct Clipper {
  Partition<D>& P;
  int plane;
  const Hyperplane<D>& h;
  double eps;
  // Per vertex, filled only for the vertices of the cells the plane may cross: the cut that
  // `side` and `dist` were last computed for, the side (-1, 0, +1) and the signed distance.
  std::vector<int>& stamp;
  std::vector<signed char>& side;
  std::vector<double>& dist;
  std::unordered_map<std::uint64_t, int> crossing;  // edge (a, b), a < b -> new vertex

  void classify(int v) {
    if (stamp[std::size_t(v)] == plane) return;
    stamp[std::size_t(v)] = plane;
    const double d = h.signedDistance(P.vertices[std::size_t(v)]);
    dist[std::size_t(v)] = d;
    side[std::size_t(v)] = std::abs(d) <= eps ? 0 : (d > 0 ? 1 : -1);
    if (side[std::size_t(v)] == 0) add_plane(P.vertex_planes[std::size_t(v)], plane);
  }

  int cross(int a, int b) {
    if (a > b) std::swap(a, b);
    const std::uint64_t key = (std::uint64_t(a) << 32) | std::uint64_t(b);
    auto it = crossing.find(key);
    if (it != crossing.end()) return it->second;
    const double t = dist[a] / (dist[a] - dist[b]);
    const Vec<D> x = P.vertices[a] + t * (P.vertices[b] - P.vertices[a]);
    std::vector<int> planes = common_planes(P.vertex_planes[a], P.vertex_planes[b]);
    add_plane(planes, plane);
    const int id = int(P.vertices.size());
    P.vertices.push_back(x);
    P.vertex_planes.push_back(planes);
    stamp.push_back(plane);
    side.push_back(0);
    dist.push_back(0.0);
    crossing.emplace(key, id);
    return id;
  }

  // Splits a face into its parts on the positive and negative side (empty when absent) and
  // collects the face's points on the plane.
  void split(const FaceT<D>& f, FaceT<D>& pos, FaceT<D>& neg, std::vector<int>& on) {
    pos.plane = neg.plane = f.plane;
    const int n = int(f.vertices.size());
    const int edges = D == 2 ? 1 : n;
    for (int i = 0; i < n; ++i) {
      const int a = f.vertices[i];
      if (side[a] >= 0) pos.vertices.push_back(a);
      if (side[a] <= 0) neg.vertices.push_back(a);
      if (side[a] == 0) on.push_back(a);
      if (i < edges) {
        const int b = f.vertices[(i + 1) % n];
        if (side[a] * side[b] < 0) {
          const int c = cross(a, b);
          pos.vertices.push_back(c);
          neg.vertices.push_back(c);
          on.push_back(c);
        }
      }
    }
    auto keep = [&](FaceT<D>& g, int s) {
      bool strict = false;
      for (int v : g.vertices) strict |= side[v] == s;
      if (!strict || int(g.vertices.size()) < D) g.vertices.clear();
    };
    keep(pos, 1);
    keep(neg, -1);
  }
};

}  // namespace

template <int D>
double Partition<D>::tolerance_length() const {
  return tolerance * domain.diagonal().norm();
}

template <int D>
Partition<D> partition_domain(const Box<D>& domain, const std::vector<Hyperplane<D>>& cuts,
                              const Options& options) {
  Partition<D> P;
  P.domain = domain;
  P.tolerance = options.partition_tolerance;
  initial_box(P);
  const double eps = options.partition_tolerance * domain.diagonal().norm();
  // A cell whose box lies beyond eps + slack of a hyperplane lies wholly on one side of it, so
  // a cut reads the vertices of the cells it may cross only, not of every cell (slack: far above
  // the rounding of the box test, also for a domain far from the origin, so that test never
  // decides what the vertices would not).
  const double slack =
      1e-12 * (domain.diagonal().norm() + domain.min().cwiseAbs().maxCoeff() + domain.max().cwiseAbs().maxCoeff());
  auto box_of = [&P](const typename Partition<D>::Cell& cell) {
    Box<D> b;
    for (const auto& f : cell.faces)
      for (int v : f.vertices) b.extend(P.vertices[std::size_t(v)]);
    return b;
  };
  std::vector<Box<D>> boxes{box_of(P.cells[0])};
  std::vector<int> stamp(P.vertices.size(), -1);
  std::vector<signed char> side(P.vertices.size(), 0);
  std::vector<double> dist(P.vertices.size(), 0.0);
  const char* cuts_are = D == 2 ? " lines" : " planes";
  // The cells' sides, word by word (bits[w][c]: cuts 64 w .. 64 w + 63 of cell c), so that a cut
  // writes one array in order rather than every cell's own key.
  std::vector<std::vector<std::uint64_t>> bits;

  for (std::size_t k = 0; k < cuts.size(); ++k) {
    Hyperplane<D> h = cuts[k];
    h.normalize();
    P.hyperplanes.push_back(h);
    Clipper<D> C{P, int(P.hyperplanes.size()) - 1, P.hyperplanes.back(), eps, stamp, side, dist, {}};
    const Vec<D> abs_normal = h.normal().cwiseAbs();
    const std::size_t word = k / 64;
    const std::uint64_t bit = std::uint64_t(1) << (k % 64);
    // A split cell's positive part takes its place, its negative part goes at the end.
    const std::size_t n = P.cells.size();
    if (k % 64 == 0) bits.emplace_back(n, 0);
    std::vector<std::uint64_t>& sides = bits[word];
    for (std::size_t c = 0; c < n; ++c) {
      auto& cell = P.cells[c];
      const double centre = h.signedDistance(boxes[c].center());
      const double reach = abs_normal.dot(boxes[c].sizes()) / 2;
      bool has_pos = centre - reach > eps + slack, has_neg = centre + reach < -eps - slack;
      if (!has_pos && !has_neg)
        for (auto& f : cell.faces)
          for (int v : f.vertices) {
            C.classify(v);
            has_pos |= side[std::size_t(v)] > 0;
            has_neg |= side[std::size_t(v)] < 0;
          }
      if (!(has_pos && has_neg)) {
        if (!has_neg) sides[c] |= bit;
        continue;
      }
      for (auto& b : bits) b.push_back(b[c]);   // the negative part, at the end
      sides[c] |= bit;
      typename Partition<D>::Cell cp, cn;
      std::vector<int> on;
      for (auto& f : cell.faces) {
        FaceT<D> fp, fn;
        C.split(f, fp, fn, on);
        if (!fp.vertices.empty()) cp.faces.push_back(std::move(fp));
        if (!fn.vertices.empty()) cn.faces.push_back(std::move(fn));
      }
      std::sort(on.begin(), on.end());
      on.erase(std::unique(on.begin(), on.end()), on.end());
      FaceT<D> capp, capn;
      capp.plane = capn.plane = C.plane;
      capp.vertices = order_face<D>(on, P.vertices, -h.normal());
      capn.vertices = order_face<D>(on, P.vertices, h.normal());
      cp.faces.push_back(std::move(capp));
      cn.faces.push_back(std::move(capn));
      boxes[c] = box_of(cp);
      boxes.push_back(box_of(cn));
      P.cells[c] = std::move(cp);
      P.cells.push_back(std::move(cn));
    }
    if (P.cells.size() > options.max_cells)
      throw InputError("", "sections", "the first " + std::to_string(k + 1) + " of " + std::to_string(cuts.size()) +
                                           cuts_are + " already cut the domain into " + std::to_string(P.cells.size()) +
                                           " cells, over the limit of " + std::to_string(options.max_cells) +
                                           " (max_cells); use fewer sections");
  }

  for (std::size_t c = 0; c < P.cells.size(); ++c)
    for (const auto& b : bits) P.cells[c].key.push_back(b[c]);
  // The cells in the order of the cuts that split them: two cells come in the order of the first
  // cut that tells them apart, the one on its positive side first. So the first cell holding a
  // face on a cut, whose cycle the face mesh takes its frame (and its lattice) from, is always
  // the one on the cut's positive side, whatever the order of the sections.
  std::vector<int> order(P.cells.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&P](int a, int b) {
    const auto &ka = P.cells[std::size_t(a)].key, &kb = P.cells[std::size_t(b)].key;
    for (std::size_t w = 0; w < ka.size(); ++w)
      if (const std::uint64_t x = ka[w] ^ kb[w]) return (ka[w] & x & (~x + 1)) != 0;
    return false;
  });
  std::vector<typename Partition<D>::Cell> ordered;
  ordered.reserve(P.cells.size());
  for (int c : order) ordered.push_back(std::move(P.cells[std::size_t(c)]));
  P.cells = std::move(ordered);

  std::vector<std::pair<std::vector<std::uint64_t>, int>> sorted;
  for (int c = 0; c < int(P.cells.size()); ++c) sorted.push_back({P.cells[c].key, c});
  std::sort(sorted.begin(), sorted.end());
  for (const auto& [key, c] : sorted) {
    P.keys.insert(P.keys.end(), key.begin(), key.end());
    P.key_cells.push_back(c);
  }
  return P;
}

template <int D>
std::vector<std::uint64_t> Partition<D>::key_of(const Vec<D>& x) const {
  std::vector<std::uint64_t> key(std::size_t(key_words()), 0);
  for (int k = 0; k < cut_count(); ++k)
    if (hyperplanes[first_cut + k].signedDistance(x) >= 0) key[k / 64] |= std::uint64_t(1) << (k % 64);
  return key;
}

template <int D>
int Partition<D>::find(const std::uint64_t* key) const {
  const int w = key_words();
  int lo = 0, hi = int(key_cells.size());   // binary search over the sorted rows of `keys`
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    const std::uint64_t* row = keys.data() + std::size_t(mid) * std::size_t(w);
    if (std::lexicographical_compare(row, row + w, key, key + w)) lo = mid + 1;
    else hi = mid;
  }
  if (lo < int(key_cells.size()) && std::equal(key, key + w, keys.data() + std::size_t(lo) * std::size_t(w)))
    return key_cells[std::size_t(lo)];
  return -1;
}

template <int D>
int Partition<D>::find(const std::vector<std::uint64_t>& key) const {
  return int(key.size()) == key_words() ? find(key.data()) : -1;
}

template <int D>
int Partition<D>::locate(const Vec<D>& x) const {
  // Without allocating for up to 256 cuts: samplers locate every point.
  int c = -1;
  if (key_words() <= 4) {
    std::uint64_t key[4] = {0, 0, 0, 0};
    for (int k = 0; k < cut_count(); ++k)
      if (hyperplanes[first_cut + k].signedDistance(x) >= 0) key[k / 64] |= std::uint64_t(1) << (k % 64);
    c = find(key);
  } else {
    c = find(key_of(x));
  }
  if (c >= 0) return c;
  // Rounding (a sliver cell thinner than the tolerance was not created): the least violated cell.
  int best = 0;
  double best_violation = std::numeric_limits<double>::infinity();
  for (int i = 0; i < int(cells.size()); ++i) {
    double violation = 0.0;
    for (const auto& f : cells[i].faces) {
      // outward normal: the side's own normal, or opposite to the cell's side of a cut
      const int s = f.plane < first_cut ? 1 : -cells[i].sign(f.plane - first_cut);
      violation = std::max(violation, s * hyperplanes[f.plane].signedDistance(x));
    }
    if (violation < best_violation) { best_violation = violation; best = i; }
  }
  return best;
}

template <int D>
std::vector<int> Partition<D>::cell_vertices(int cell) const {
  std::vector<int> ids;
  for (const auto& f : cells[cell].faces) ids.insert(ids.end(), f.vertices.begin(), f.vertices.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

template <int D>
double Partition<D>::cell_measure(int cell) const {
  // Divergence theorem over the outward-oriented faces.
  double m = 0.0;
  const Vec<D> o = vertices[cells[cell].faces[0].vertices[0]];
  for (const auto& f : cells[cell].faces) {
    if constexpr (D == 2) {
      const Vec<2> a = vertices[f.vertices[0]] - o, b = vertices[f.vertices[1]] - o;
      m += 0.5 * (a.x() * b.y() - a.y() * b.x());
    } else {
      for (std::size_t i = 1; i + 1 < f.vertices.size(); ++i) {
        const Vec<3> a = vertices[f.vertices[0]] - o, b = vertices[f.vertices[i]] - o,
                     c = vertices[f.vertices[i + 1]] - o;
        m += a.dot(b.cross(c)) / 6.0;
      }
    }
  }
  return m;
}

template struct Partition<2>;
template struct Partition<3>;
template Partition<2> partition_domain<2>(const Box<2>&, const std::vector<Hyperplane<2>>&, const Options&);
template Partition<3> partition_domain<3>(const Box<3>&, const std::vector<Hyperplane<3>>&, const Options&);

}  // namespace xsr
