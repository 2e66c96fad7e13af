#include "xsr/extract/marching_simplices.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "xsr/core/vertex_normals.h"
#include "xsr/extract/marching_squares.h"

namespace xsr {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The pieces of every label's boundary, with their vertices: a piece is a triangle (3D) or a
// segment (2D) between labels a and b, oriented outward from a (3D: its normal points towards
// b; 2D: a lies on its left).
template <int D>
struct Marcher {
  using Index = typename Grid<D>::Index;
  struct Piece {
    std::array<int, D> v;
    std::uint8_t a, b;
  };
  const LabelGrid<D>& lg;
  const Grid<D>& g;
  std::vector<Vec<D>> pos;   // where each vertex lies
  std::vector<Vec<D>> ref;   // where it would lie at the middle of its edge, face or simplex: orientation only
  std::unordered_map<std::int64_t, int> edge_vertex;
  std::map<std::array<std::int64_t, 3>, int> face_vertex;
  std::vector<Piece> pieces;

  explicit Marcher(const LabelGrid<D>& l) : lg(l), g(l.fields[0]) {}

  // Samples named on the grid padded by one layer (beyond the grid: the outside).
  std::int64_t pid(const Index& p) const {
    std::int64_t i = 0;
    for (int a = D - 1; a >= 0; --a) i = i * (std::int64_t(g.size[a]) + 2) + (p[a] + 1);
    return i;
  }
  std::int64_t padded_count() const {
    std::int64_t n = 1;
    for (int a = 0; a < D; ++a) n *= std::int64_t(g.size[a]) + 2;
    return n;
  }
  bool in_grid(const Index& p) const { return (p.array() >= 0).all() && (p.array() < g.size.array()).all(); }
  int label(const Index& p) const { return in_grid(p) ? lg.label[std::size_t(g.index(p))] : 0; }
  double field(int l, const Index& p) const {
    return in_grid(p) ? lg.fields[std::size_t(l)].value(p) : (l == 0 ? inf : -inf);
  }
  Vec<D> point(const Index& p) const { return g.origin + g.spacing * p.template cast<double>(); }

  int add_vertex(const Vec<D>& x, const Vec<D>& r) {
    pos.push_back(x);
    ref.push_back(r);
    return int(pos.size()) - 1;
  }
  // The crossing on the edge p-q (different labels): where F_a - F_b = 0, computed from the end
  // named first so that every simplex around the edge gets the same point.
  int edge(Index p, Index q) {
    if (pid(q) < pid(p)) std::swap(p, q);
    const std::int64_t key = pid(p) * padded_count() + pid(q);
    const auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const int a = label(p), b = label(q);
    const double dp = field(a, p) - field(b, p), dq = field(a, q) - field(b, q);
    const double t = crossing_parameter(dp, dq, 0.0);
    const int id = add_vertex(point(p) + t * (point(q) - point(p)), 0.5 * (point(p) + point(q)));
    edge_vertex.emplace(key, id);
    return id;
  }
  // The vertex of a triangle face with three labels: the mean of its three crossings.
  int face(const Index& x, const Index& y, const Index& z) {
    std::array<std::int64_t, 3> key{pid(x), pid(y), pid(z)};
    std::sort(key.begin(), key.end());
    const auto it = face_vertex.find(key);
    if (it != face_vertex.end()) return it->second;
    const int e[3] = {edge(x, y), edge(y, z), edge(z, x)};
    const int id = add_vertex((pos[e[0]] + pos[e[1]] + pos[e[2]]) / 3.0, (point(x) + point(y) + point(z)) / 3.0);
    face_vertex.emplace(key, id);
    return id;
  }
  // Adds the piece, oriented so that `inside` (a corner of label a) lies behind it (3D) or on
  // its left (2D), judged on the reference positions, where it never lies on the piece's plane.
  void add(std::array<int, D> v, int a, int b, const Index& inside) {
    const Vec<D> c = point(inside);
    if constexpr (D == 3) {
      const Vec<3> n = (ref[v[1]] - ref[v[0]]).cross(ref[v[2]] - ref[v[0]]);
      if (n.dot(c - ref[v[0]]) > 0) std::swap(v[1], v[2]);
    } else {
      const Vec<2> d = ref[v[1]] - ref[v[0]], w = c - ref[v[0]];
      if (d.x() * w.y() - d.y() * w.x() < 0) std::swap(v[0], v[1]);
    }
    pieces.push_back({v, std::uint8_t(a), std::uint8_t(b)});
  }

  // One simplex (corners s[0..D], labels l): its pieces.
  void simplex(const std::array<Index, D + 1>& s) {
    std::array<int, D + 1> l;
    for (int i = 0; i <= D; ++i) l[i] = label(s[i]);
    std::array<int, D + 1> sorted = l;
    std::sort(sorted.begin(), sorted.end());
    const int distinct = int(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    if (distinct == 1) return;
    if constexpr (D == 2) {
      if (distinct == 2) {   // one corner o against the other two: one segment
        int o = 0;
        for (int i = 0; i < 3; ++i)
          if (l[i] != l[(i + 1) % 3] && l[i] != l[(i + 2) % 3]) o = i;
        const int s1 = (o + 1) % 3, s2 = (o + 2) % 3;
        add({edge(s[o], s[s1]), edge(s[o], s[s2])}, l[o], l[s1], s[o]);
        return;
      }
      int e[3];
      for (int i = 0; i < 3; ++i) e[i] = edge(s[i], s[(i + 1) % 3]);
      const int c = add_vertex((pos[e[0]] + pos[e[1]] + pos[e[2]]) / 3.0, (point(s[0]) + point(s[1]) + point(s[2])) / 3.0);
      for (int i = 0; i < 3; ++i) add({c, e[i]}, l[i], l[(i + 1) % 3], s[i]);
    } else {
      if (distinct == 2) {
        int count_first = 0;
        for (int i = 0; i < 4; ++i) count_first += l[i] == l[0];
        if (count_first == 1 || count_first == 3) {   // one corner u against three: a triangle
          int u = 0;
          for (int i = 0; i < 4; ++i) {
            int same = 0;
            for (int j = 0; j < 4; ++j) same += l[j] == l[i];
            if (same == 1) u = i;
          }
          std::array<int, 3> v;
          int n = 0, other = 0;
          for (int j = 0; j < 4; ++j)
            if (j != u) { v[std::size_t(n++)] = edge(s[u], s[j]); other = l[j]; }
          add(v, l[u], other, s[u]);
          return;
        }
        // Two against two: the quad of the four crossings, split along its shorter diagonal.
        int A[2], B[2], na = 0, nb = 0;
        for (int i = 0; i < 4; ++i) (l[i] == l[0] ? A[na++] : B[nb++]) = i;
        const int m11 = edge(s[A[0]], s[B[0]]), m12 = edge(s[A[0]], s[B[1]]);
        const int m22 = edge(s[A[1]], s[B[1]]), m21 = edge(s[A[1]], s[B[0]]);
        const int a = l[A[0]], b = l[B[0]];
        if ((pos[m11] - pos[m22]).squaredNorm() <= (pos[m12] - pos[m21]).squaredNorm()) {
          add({m11, m12, m22}, a, b, s[A[0]]);
          add({m11, m22, m21}, a, b, s[A[0]]);
        } else {
          add({m12, m22, m21}, a, b, s[A[0]]);
          add({m12, m21, m11}, a, b, s[A[0]]);
        }
        return;
      }
      // Three or four labels: every piece is a triangle from the simplex's own vertex to a
      // segment of the labels' boundary on one of its faces.
      Vec<3> mean = Vec<3>::Zero();
      int crossings = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (l[i] != l[j]) { mean += pos[edge(s[i], s[j])]; ++crossings; }
      const int c = add_vertex(mean / crossings, (point(s[0]) + point(s[1]) + point(s[2]) + point(s[3])) / 4.0);
      for (int skip = 0; skip < 4; ++skip) {
        int f[3], n = 0;
        for (int i = 0; i < 4; ++i)
          if (i != skip) f[n++] = i;
        const int la = l[f[0]], lb = l[f[1]], lc = l[f[2]];
        if (la == lb && lb == lc) continue;
        if (la != lb && lb != lc && la != lc) {
          const int cf = face(s[f[0]], s[f[1]], s[f[2]]);
          for (int i = 0; i < 3; ++i) {
            const int x = f[i], y = f[(i + 1) % 3];
            add({c, cf, edge(s[x], s[y])}, l[x], l[y], s[x]);
          }
          continue;
        }
        const int o = la != lb && la != lc ? f[0] : lb != la && lb != lc ? f[1] : f[2];
        int t[2], m = 0;
        for (int i = 0; i < 3; ++i)
          if (f[i] != o) t[m++] = f[i];
        add({c, edge(s[o], s[t[0]]), edge(s[o], s[t[1]])}, l[o], l[t[0]], s[o]);
      }
    }
  }

  void run() {
    // The D! simplices of a cube: corner 0, then one axis after another (a permutation), to the
    // opposite corner.
    std::array<int, D> perm;
    for (int a = 0; a < D; ++a) perm[std::size_t(a)] = a;
    std::vector<std::array<int, D>> perms;
    do perms.push_back(perm);
    while (std::next_permutation(perm.begin(), perm.end()));
    for_each_mixed_cube<D>(lg, [&](const Index& lo) {
      int first = -1;
      bool mixed = false;
      for (int c = 0; c < (1 << D) && !mixed; ++c) {
        Index p;
        for (int a = 0; a < D; ++a) p[a] = lo[a] + ((c >> a) & 1);
        const int l = label(p);
        mixed = first >= 0 && l != first;
        first = l;
      }
      if (!mixed) return;
      for (const auto& pm : perms) {
        std::array<Index, D + 1> s;
        s[0] = lo;
        for (int k = 0; k < D; ++k) {
          s[std::size_t(k + 1)] = s[std::size_t(k)];
          s[std::size_t(k + 1)][pm[std::size_t(k)]] += 1;
        }
        simplex(s);
      }
    });
  }

  // The pieces of label index l (l = 0: the occupied region's boundary), outward from it.
  std::vector<std::array<int, D>> boundary_of(int l) const {
    std::vector<std::array<int, D>> out;
    for (const Piece& p : pieces) {
      const bool from = l == 0 ? p.b == 0 : p.a == l;
      const bool to = l == 0 ? p.a == 0 : p.b == l;
      if (from) out.push_back(p.v);
      if (to) {
        std::array<int, D> r = p.v;
        std::swap(r[0], r[1]);
        out.push_back(r);
      }
    }
    return out;
  }
};

TriangleMesh mesh_of(const Marcher<3>& m, const std::vector<std::array<int, 3>>& tris) {
  TriangleMesh out;
  std::unordered_map<int, int> local;
  std::vector<int> global;
  out.F.resize(Eigen::Index(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto it = local.emplace(tris[t][std::size_t(k)], int(global.size()));
      if (it.second) global.push_back(tris[t][std::size_t(k)]);
      out.F(Eigen::Index(t), k) = it.first->second;
    }
  out.V.resize(Eigen::Index(global.size()), 3);
  for (std::size_t i = 0; i < global.size(); ++i) out.V.row(Eigen::Index(i)) = m.pos[std::size_t(global[i])].transpose();
  area_weighted_normals(out);
  return out;
}

MultiPolygon2 region_of(const Marcher<2>& m, const std::vector<std::array<int, 2>>& segments, const WarningCallback& warn) {
  std::unordered_map<int, int> next;
  for (const auto& s : segments)
    if (!next.emplace(s[0], s[1]).second) throw std::logic_error("marching_triangles: a vertex starts two segments");
  std::vector<Points<2>> rings;
  while (!next.empty()) {
    const int start = next.begin()->first;
    std::vector<int> ring;
    int k = start;
    do {
      const auto it = next.find(k);
      if (it == next.end()) throw std::logic_error("marching_triangles: open ring");
      ring.push_back(k);
      k = it->second;
      next.erase(it);
    } while (k != start);
    Points<2> P(Eigen::Index(ring.size()), 2);
    for (std::size_t i = 0; i < ring.size(); ++i) P.row(Eigen::Index(i)) = m.pos[std::size_t(ring[i])].transpose();
    rings.push_back(std::move(P));
  }
  return polygons_from_rings(rings, warn);
}

}  // namespace

std::vector<TriangleMesh> marching_tetrahedra(const LabelGrid<3>& lg, TriangleMesh* occupied) {
  Marcher<3> m(lg);
  m.run();
  std::vector<TriangleMesh> out;
  for (int l = 1; l < int(lg.labels.size()); ++l) out.push_back(mesh_of(m, m.boundary_of(l)));
  if (occupied) *occupied = mesh_of(m, m.boundary_of(0));
  return out;
}

std::vector<MultiPolygon2> marching_triangles(const LabelGrid<2>& lg, MultiPolygon2* occupied, const WarningCallback& warn) {
  Marcher<2> m(lg);
  m.run();
  std::vector<MultiPolygon2> out;
  for (int l = 1; l < int(lg.labels.size()); ++l) out.push_back(region_of(m, m.boundary_of(l), warn));
  if (occupied) *occupied = region_of(m, m.boundary_of(0), warn);
  return out;
}

}  // namespace xsr
