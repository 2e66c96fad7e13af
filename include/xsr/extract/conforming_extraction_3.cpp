// Plane-conforming extraction in 3D (conforming_extraction.h; docs/method.md explains it).
//
// Grid cubes that no cutting plane touches are left to marching cubes. A cube that a plane
// touches and where the surface may pass is cut by its planes into convex pieces, and each
// piece is polygonised on its own: the zero set is traced on every face of the piece, and the
// closed loops it forms become triangles (as marching cubes makes them where none would lie in
// a face of the piece, else a fan around a point inside the piece). On a piece face that lies on a plane the zero set is that plane's contour,
// clipped to the face; elsewhere it is the linear interpolation of the vertex values along the
// edges (grid samples, and on a plane the in-plane signed distance to its contours), with a
// plane's edges crossed where its contours cross them. Everything a neighbour also sees (the
// vertices, the crossings, the pairing of crossings on a face) is computed from names both
// sides share, so both compute the same numbers and the pieces join.
//
// Robustness: planes are tested against grid samples in floating point with a tolerance, and
// a vertex within it of a plane counts as on the plane; contour against face predicates are
// exact (CGAL's filtered orientation) with contour points symbolically shifted by (e, e^2) in
// the plane's projected coordinates, so no contour point lies on a face edge or a grid line.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <tuple>
#include <utility>
#include <sstream>
#include <vector>

#include "xsr/core/mesh_components.h"
#include "xsr/core/planar.h"
#include "xsr/extract/conforming_extraction.h"
#include "xsr/extract/marching_cubes.h"
#include "xsr/extract/marching_squares.h"

namespace xsr {
namespace {

using Vec3 = Vec<3>;
using Id = std::int64_t;
using K2 = CGAL::Exact_predicates_inexact_constructions_kernel;

// Where the sections' data do not fit together (contours of two planes that disagree on their
// common line) or a configuration this extraction does not handle: marching cubes takes over.
struct Unfit : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct P2 {
  double x, y;
};

int orient(P2 a, P2 b, P2 c) { return int(CGAL::orientation(K2::Point_2(a.x, a.y), K2::Point_2(b.x, b.y), K2::Point_2(c.x, c.y))); }

// Side (+1 left, -1 right) of the contour point a, shifted by (e, e^2), of the line u -> v.
int side_of_line(P2 u, P2 v, P2 a) {
  if (const int o = orient(u, v, a)) return o;
  if (v.y != u.y) return v.y > u.y ? -1 : 1;
  return v.x > u.x ? 1 : (v.x < u.x ? -1 : 0);
}
// Side of the point q of the contour segment a -> b, shifted by (e, e^2).
int side_of_segment(P2 a, P2 b, P2 q) {
  if (const int o = orient(a, b, q)) return o;
  if (b.y != a.y) return b.y > a.y ? 1 : -1;
  return b.x > a.x ? -1 : (b.x < a.x ? 1 : 0);
}
bool crosses(P2 a, P2 b, P2 u, P2 v) {
  return side_of_line(u, v, a) != side_of_line(u, v, b) && side_of_segment(a, b, u) != side_of_segment(a, b, v);
}

// floor((x - origin) / h) clamped to [lo, hi], clamped before the conversion to int: a plane
// far outside the grid (one that misses the domain) would overflow it.
int grid_index(double x, double origin, double h, int lo, int hi) {
  const double k = std::floor((x - origin) / h);
  if (!(k >= lo)) return lo;
  return k > hi ? hi : int(k);
}

// One cutting plane, its contours and a bucket grid over the grid's columns along its dominant axis.
struct PlaneData {
  Vec3 n = Vec3::UnitZ();
  double d = 0.0;
  int ax = 2, u = 0, w = 1;
  std::vector<Vec3> pts, inward;   // contour points; per segment (point i -> next[i]) its inward normal
  std::vector<int> next;
  std::vector<P2> q;               // the points projected along ax
  int cu = 0, cw = 0;              // columns per projected axis (lower index from -1)
  double ou = 0, ow = 0, h = 1;
  std::vector<int> cell_start, cell_item, row_start, row_item;

  double s(const Vec3& x) const { return n.dot(x) + d; }
  P2 project(const Vec3& x) const { return {x[u], x[w]}; }
  int col_u(double x) const { return grid_index(x, ou, h, -1, cu - 2); }
  int col_w(double x) const { return grid_index(x, ow, h, -1, cw - 2); }
  int cell(int iu, int iw) const { return (iw + 1) * cu + (iu + 1); }

  // Even-odd inside test of the point (ray towards +u).
  bool inside(P2 p) const {
    const int r = col_w(p.y) + 1;
    bool in = false;
    for (int k = row_start[r]; k < row_start[r + 1]; ++k) {
      const int i = row_item[k];
      const P2 a = q[i], b = q[next[i]];
      if (a.x < p.x && b.x < p.x) continue;
      const bool aa = a.y >= p.y, ba = b.y >= p.y;
      if (aa == ba) continue;
      if ((side_of_segment(a, b, p) > 0) == ba) in = !in;
    }
    return in;
  }
  // Distance from x (on the plane) to the contours, exact up to 4 spacings, else 4 spacings.
  double distance(const Vec3& x) const {
    const P2 p = project(x);
    const int iu = col_u(p.x), iw = col_w(p.y);
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= 4; ++r) {
      for (int b = iw - r; b <= iw + r; ++b)
        for (int a = iu - r; a <= iu + r; ++a) {
          if (std::max(std::abs(a - iu), std::abs(b - iw)) != r || a < -1 || b < -1 || a > cu - 2 || b > cw - 2) continue;
          const int c = cell(a, b);
          for (int k = cell_start[c]; k < cell_start[c + 1]; ++k) {
            const int i = cell_item[k];
            const Vec3 A = pts[i], B = pts[next[i]], e = B - A;
            const double l2 = e.squaredNorm();
            const double t = l2 > 0 ? std::clamp((x - A).dot(e) / l2, 0.0, 1.0) : 0.0;
            best = std::min(best, (A + t * e - x).norm());
          }
        }
      if (best <= r * h) return best;
    }
    return std::min(best, 4 * h);
  }
  // The contour segments in the cells that the box [lo, hi] (projected) touches, sorted.
  std::vector<int> segments_near(P2 lo, P2 hi) const {
    std::vector<int> out;
    for (int b = col_w(lo.y); b <= col_w(hi.y); ++b)
      for (int a = col_u(lo.x); a <= col_u(hi.x); ++a) {
        const int c = cell(a, b);
        out.insert(out.end(), cell_item.begin() + cell_start[c], cell_item.begin() + cell_start[c + 1]);
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
};

// Plane `index` of S; hyperplanes: every section's.
PlaneData plane_data(const Sections<3>& S, const std::vector<Hyperplane<3>>& hyperplanes, std::size_t index, const Grid<3>& g) {
  const Section<3>& sec = S.sections[index];
  PlaneData P;
  const Hyperplane<3>& H = hyperplanes[index];
  P.n = H.normal();
  P.d = H.offset();
  P.n.cwiseAbs().maxCoeff(&P.ax);
  P.u = (P.ax + 1) % 3;
  P.w = (P.ax + 2) % 3;
  P.h = g.spacing;
  P.ou = g.origin[P.u];
  P.ow = g.origin[P.w];
  P.cu = g.size[P.u] + 1;
  P.cw = g.size[P.w] + 1;
  const auto inward = inward_edge_normals(sec.contours, P.n);
  for (std::size_t c = 0; c < sec.contours.size(); ++c) {
    const Points<3>& C = sec.contours[c];
    const int first = int(P.pts.size()), m = int(C.rows());
    if (m < 3) continue;
    for (int i = 0; i < m; ++i) {
      // A contour point on a grid plane would be a crossing too (two vertices at one place):
      // it moves 1e-9 spacings along its plane, off the grid plane. (Not on another cutting
      // plane: there it is where the two sections meet.)
      Vec3 x = C.row(i).transpose();
      bool on_other = false;
      for (std::size_t o = 0; o < hyperplanes.size(); ++o)
        on_other = on_other || (o != index && std::abs(hyperplanes[o].signedDistance(x)) <= 1e-9 * g.spacing);
      for (int a = 0; a < 3 && !on_other; ++a) {
        const double r = (x[a] - g.origin[a]) / g.spacing, off = r - std::round(r);
        const Vec3 t = Vec3::Unit(a) - P.n[a] * P.n;
        if (std::abs(off) < 1e-9 && t.norm() > 1e-3) x += (off < 0 ? -1.0 : 1.0) * 1e-9 * g.spacing * t / t[a];
      }
      P.pts.push_back(x);
      P.inward.push_back(inward[c][std::size_t(i)]);
      P.next.push_back(first + (i + 1) % m);
    }
  }
  for (const Vec3& x : P.pts) P.q.push_back(P.project(x));
  // Buckets: every cell (and row) that a segment's box, padded, touches.
  const double pad = 1e-7 * P.h;
  std::vector<std::pair<int, int>> cells, rows;
  for (int i = 0; i < int(P.pts.size()); ++i) {
    const P2 a = P.q[i], b = P.q[P.next[i]];
    const int u0 = P.col_u(std::min(a.x, b.x) - pad), u1 = P.col_u(std::max(a.x, b.x) + pad);
    const int w0 = P.col_w(std::min(a.y, b.y) - pad), w1 = P.col_w(std::max(a.y, b.y) + pad);
    for (int w = w0; w <= w1; ++w) {
      rows.push_back({w + 1, i});
      for (int u = u0; u <= u1; ++u) cells.push_back({P.cell(u, w), i});
    }
  }
  auto csr = [](std::vector<std::pair<int, int>>& items, int n, std::vector<int>& start, std::vector<int>& item) {
    std::sort(items.begin(), items.end());
    start.assign(std::size_t(n) + 1, 0);
    for (const auto& [c, i] : items) ++start[std::size_t(c) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    item.resize(items.size());
    for (std::size_t k = 0; k < items.size(); ++k) item[k] = items[k].second;
  };
  csr(cells, P.cu * P.cw, P.cell_start, P.cell_item);
  csr(rows, P.cw, P.row_start, P.row_item);
  return P;
}

// A vertex of a piece: the three planes it was made from, sorted. Grid planes (axis a, index
// i from -1) are a * stride + i + 1; cutting plane p is 3 * stride + p.
using VKey = std::array<int, 3>;

struct VertexInfo {
  Vec3 x;
  std::vector<int> on;   // the cutting planes it lies on, ascending
  double f = 0.0;        // its value: a sample, or the in-plane signed distance on on[0]
  bool in = false;       // f >= 0
  bool grid = false;     // a plain grid sample (on no plane)
  int ijk[3] = {0, 0, 0};
};

struct Face {
  int support = 0;
  int plane = -1;            // the cutting plane it lies on, or -1
  Vec3 normal;               // outward
  std::vector<VKey> v;       // counter-clockwise seen from outside
};
using Piece = std::vector<Face>;

struct Crossing {
  Id id = 0;
  Vec3 x;
  double t = 0.0;    // along the edge, from its first vertex
  int seg = -1;      // the contour segment (of the face's plane) it lies on, if any
  double sp = 0.0;   // along that segment
  double k1 = 0.0, k2 = 0.0;   // how t moves with the contours' shift (e, e^2): orders crossings at one point
  bool entering = false;       // on a face of the segment's plane: the segment enters the face here
};

struct KeyHash {
  std::size_t operator()(const std::array<std::int64_t, 9>& k) const {
    std::size_t h = 1469598103934665603ull;
    for (std::int64_t v : k) h = (h ^ std::size_t(v)) * 1099511628211ull;
    return h;
  }
};

// Two sections' contours cross their common line at points a little apart (drawn or scanned
// data rarely agree exactly; polygons of one smooth shape cut chords): between such points the
// two planes would give the line's points opposite sides. Each pair of crossings (paired in
// order along the line, the same count on both, at most max_gap apart) moves to its midpoint,
// which is inserted into both contours' segments, so that the order of the sections does not
// matter. Returns how many pairs were moved and the largest gap.
std::pair<int, double> meet_on_common_lines(Sections<3>& S, double max_gap, double min_gap) {
  struct Hit {
    double along;
    std::size_t contour;
    int segment;
    Vec3 x;
  };
  auto hits = [](const Section<3>& sec, const Hyperplane<3>& other, const Vec3& dir) {
    std::vector<Hit> out;
    for (std::size_t c = 0; c < sec.contours.size(); ++c) {
      const Points<3>& C = sec.contours[c];
      for (int i = 0; i < C.rows(); ++i) {
        const Vec3 a = C.row(i).transpose(), b = C.row((i + 1) % C.rows()).transpose();
        const double sa = other.signedDistance(a), sb = other.signedDistance(b);
        if ((sa >= 0) == (sb >= 0)) continue;
        const Vec3 x = a + sa / (sa - sb) * (b - a);
        out.push_back({x.dot(dir), c, i, x});
      }
    }
    std::sort(out.begin(), out.end(), [](const Hit& l, const Hit& r) { return l.along < r.along; });
    return out;
  };
  // Per (section, contour): points to insert after each segment's start.
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::pair<int, Vec3>>> insert;
  int count = 0;
  double largest = 0.0;
  for (std::size_t p = 0; p < S.sections.size(); ++p)
    for (std::size_t q = p + 1; q < S.sections.size(); ++q) {
      const Hyperplane<3> P = S.sections[p].hyperplane(), Q = S.sections[q].hyperplane();
      const Vec3 dir = P.normal().cross(Q.normal());
      if (dir.norm() < 1e-6) continue;
      const std::vector<Hit> hp = hits(S.sections[p], Q, dir.normalized()), hq = hits(S.sections[q], P, dir.normalized());
      if (hp.empty() || hp.size() != hq.size()) continue;
      for (std::size_t k = 0; k < hp.size(); ++k) {
        const double gap = (hp[k].x - hq[k].x).norm();
        if (gap <= min_gap || gap > max_gap) continue;
        // Both to their midpoint (on the line too): neither section's order in the file decides.
        const Vec3 m = 0.5 * (hp[k].x + hq[k].x);
        insert[{p, hp[k].contour}].push_back({hp[k].segment, m});
        insert[{q, hq[k].contour}].push_back({hq[k].segment, m});
        ++count;
        largest = std::max(largest, gap);
      }
    }
  for (auto& [key, points] : insert) {
    Points<3>& C = S.sections[key.first].contours[key.second];
    std::vector<Vec3> out;
    for (int i = 0; i < C.rows(); ++i) {
      const Vec3 a = C.row(i).transpose(), b = C.row((i + 1) % C.rows()).transpose();
      out.push_back(a);
      std::vector<std::pair<double, Vec3>> here;
      for (const auto& [seg, x] : points)
        if (seg == i) here.push_back({(x - a).dot(b - a), x});
      std::sort(here.begin(), here.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
      for (const auto& h : here) out.push_back(h.second);
    }
    C.resize(Eigen::Index(out.size()), 3);
    for (std::size_t i = 0; i < out.size(); ++i) C.row(Eigen::Index(i)) = out[i].transpose();
  }
  return {count, largest};
}

// Meshes cubes into its own patch. Several run side by side on parts of the cubes; every
// vertex they make keeps the name it was made from (empty for a fan's centre, which no other
// cube uses), so that the parts' vertices can be joined by name afterwards.
class Extractor {
 public:
  Extractor(const Grid<3>& grid, const std::vector<PlaneData>& plane_data) : g(grid), planes(plane_data) {
    stride = std::max({g.size[0], g.size[1], g.size[2]}) + 3;
    tol = 1e-9 * g.spacing;
  }

  // The cubes that some plane touches (within tol) where the surface may pass, sorted.
  std::vector<Id> cubes_to_mesh() const {
    std::vector<Id> needed;
    for (int p = 0; p < int(planes.size()); ++p) find_cubes(p, needed);
    std::sort(needed.begin(), needed.end());
    needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
    return needed;
  }

  // Meshes cubes[begin, end), each with every plane that touches it, into patch.
  void run(const std::vector<Id>& cubes, std::size_t begin, std::size_t end) {
    out = &patch;
    const int nx = g.size[0] + 1, ny = g.size[1] + 1;
    for (std::size_t a = begin; a < end; ++a) {
      const Id c = cubes[a];
      const int i = int(c % nx) - 1, j = int((c / nx) % ny) - 1, k = int(c / (Id(nx) * ny)) - 1;
      std::vector<int> ps;
      for (int p = 0; p < int(planes.size()); ++p)
        if (touches(p, i, j, k)) ps.push_back(p);
      mesh_cube(i, j, k, ps);
      patch.cubes.push_back(c);
    }
  }

  CubePatch patch;
  std::vector<char> on_contour;                 // per patch vertex
  std::vector<std::vector<std::int64_t>> name;  // per patch vertex

 private:
  const Grid<3>& g;
  const std::vector<PlaneData>& planes;
  int stride = 0;
  double tol = 0.0;
  CubePatch* out = nullptr;
  std::unordered_map<std::array<std::int64_t, 9>, Id, KeyHash> registry;
  std::map<std::vector<std::int64_t>, Id> bends;

  // Per cube being meshed.
  std::vector<int> cube_planes;
  std::map<VKey, VertexInfo> verts;
  std::map<std::array<int, 7>, std::vector<Crossing>> edge_cache;

  int grid_support(int axis, int index) const { return axis * stride + index + 1; }
  int plane_support(int p) const { return 3 * stride + p; }
  bool is_plane(int s) const { return s >= 3 * stride; }

  double sample(int i, int j, int k) const { return mc_sample(g, i, j, k); }

  Vec3 grid_point(int i, int j, int k) const { return g.origin + g.spacing * Vec3(i, j, k); }

  // Plane p touches the cube (lower corner i, j, k) within tol.
  bool touches(int p, int i, int j, int k) const {
    const PlaneData& P = planes[std::size_t(p)];
    bool above = true, below = true;
    for (int c = 0; c < 8; ++c) {
      const double s = P.s(grid_point(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2)));
      above = above && s > tol;
      below = below && s < -tol;
    }
    return !above && !below;
  }

  // The cubes that plane p touches where the surface may pass: corners of both sides, p's
  // contours in the cube's column, or (corners evaluated, all one side) p's side there the
  // other one. Corners that the sampling settled without a value (all one side) hold no zero.
  void find_cubes(int p, std::vector<Id>& needed) const {
    const PlaneData& P = planes[std::size_t(p)];
    const double h = g.spacing;
    for (int iw = -1; iw < g.size[P.w]; ++iw)
      for (int iu = -1; iu < g.size[P.u]; ++iu) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int c = 0; c < 4; ++c) {
          const double xu = g.origin[P.u] + h * (iu + (c & 1)), xw = g.origin[P.w] + h * (iw + (c >> 1));
          const double xa = -(P.n[P.u] * xu + P.n[P.w] * xw + P.d) / P.n[P.ax];
          lo = std::min(lo, xa);
          hi = std::max(hi, xa);
        }
        const double m = 2 * tol / std::abs(P.n[P.ax]) + 1e-12 * h;
        const int k0 = grid_index(lo - m, g.origin[P.ax], h, -1, g.size[P.ax]);
        const int k1 = grid_index(hi + m, g.origin[P.ax], h, -2, g.size[P.ax] - 1);
        const int cell = P.cell(iu, iw);
        const bool contour_here = P.cell_start[cell + 1] > P.cell_start[cell];
        int side = -1;   // p's side in this column (-1: not known yet)
        for (int ia = k0; ia <= k1; ++ia) {
          int idx[3];
          idx[P.u] = iu;
          idx[P.w] = iw;
          idx[P.ax] = ia;
          if (!touches(p, idx[0], idx[1], idx[2])) continue;
          bool need = contour_here;
          if (!need) {
            int inside = 0;
            bool finite = false;
            for (int c = 0; c < 8; ++c) {
              const double v = sample(idx[0] + (c & 1), idx[1] + ((c >> 1) & 1), idx[2] + (c >> 2));
              inside += v >= 0.0;
              finite = finite || std::isfinite(v);
            }
            need = inside != 0 && inside != 8;
            if (!need && finite) {
              if (side < 0) side = P.inside({g.origin[P.u] + h * (iu + 0.5), g.origin[P.w] + h * (iw + 0.5)});
              need = side != (inside == 8);
            }
          }
          if (need) needed.push_back(mc_cube_id(g, idx[0], idx[1], idx[2]));
        }
      }
  }

  Id register_vertex(const std::array<std::int64_t, 9>& key, const Vec3& x, bool contour) {
    auto [it, fresh] = registry.emplace(key, Id(out->vertices.size()));
    if (fresh) {
      out->vertices.push_back(x);
      on_contour.push_back(contour);
      name.emplace_back(key.begin(), key.end());
    }
    return patch_key(it->second);
  }
  Id new_vertex(const Vec3& x, std::vector<std::int64_t> vertex_name = {}) {
    out->vertices.push_back(x);
    on_contour.push_back(0);
    name.push_back(std::move(vertex_name));
    return patch_key(Id(out->vertices.size()) - 1);
  }
  // The name of a vertex id: a marching-cubes key, or a patch vertex's.
  std::vector<std::int64_t> name_of(Id id) const {
    if (id >= patch_key(0)) return name[std::size_t(id - patch_key(0))];
    return {5, id};
  }

  Vec3 position(const VKey& k) const {
    int ga[3], gi[3], pl[3], ng = 0, np = 0;
    for (int s : k) {
      if (is_plane(s)) {
        pl[np++] = s - 3 * stride;
      } else {
        ga[ng] = s / stride;
        gi[ng++] = s % stride - 1;
      }
    }
    Vec3 x = Vec3::Zero();
    if (ng == 3) return grid_point(gi[0], gi[1], gi[2]);
    if (ng == 2) {
      const int c = 3 - ga[0] - ga[1];
      const PlaneData& P = planes[std::size_t(pl[0])];
      x[ga[0]] = g.origin[ga[0]] + g.spacing * gi[0];
      x[ga[1]] = g.origin[ga[1]] + g.spacing * gi[1];
      x[c] = -(P.n[ga[0]] * x[ga[0]] + P.n[ga[1]] * x[ga[1]] + P.d) / P.n[c];
      return x;
    }
    if (ng == 1) {
      const int a = ga[0], b = (a + 1) % 3, c = (a + 2) % 3;
      const double xa = g.origin[a] + g.spacing * gi[0];
      const PlaneData &P = planes[std::size_t(pl[0])], &Q = planes[std::size_t(pl[1])];
      const double r1 = -P.d - P.n[a] * xa, r2 = -Q.d - Q.n[a] * xa;
      const double det = P.n[b] * Q.n[c] - P.n[c] * Q.n[b];
      if (det == 0.0) throw Unfit("two planes meet a grid plane in no point");
      x[a] = xa;
      x[b] = (r1 * Q.n[c] - P.n[c] * r2) / det;
      x[c] = (P.n[b] * r2 - r1 * Q.n[b]) / det;
      return x;
    }
    Eigen::Matrix3d A;
    Vec3 r;
    for (int t = 0; t < 3; ++t) {
      A.row(t) = planes[std::size_t(pl[t])].n.transpose();
      r[t] = -planes[std::size_t(pl[t])].d;
    }
    const double det = A.determinant();
    if (det == 0.0) throw Unfit("three planes meet in no point");
    return A.inverse() * r;
  }

  const VertexInfo& vertex(const VKey& k) {
    auto it = verts.find(k);
    if (it != verts.end()) return it->second;
    VertexInfo v;
    v.x = position(k);
    for (int s : k)
      if (is_plane(s)) v.on.push_back(s - 3 * stride);
    for (int p : cube_planes)
      if (std::find(v.on.begin(), v.on.end(), p) == v.on.end() && std::abs(planes[std::size_t(p)].s(v.x)) <= tol) v.on.push_back(p);
    std::sort(v.on.begin(), v.on.end());
    if (!v.on.empty()) {
      const PlaneData& P = planes[std::size_t(v.on[0])];
      v.in = P.inside(P.project(v.x));
      const double dist = std::max(P.distance(v.x), 1e-9 * g.spacing);
      v.f = v.in ? dist : -dist;
    } else {
      if (is_plane(k[2])) throw Unfit("a vertex made from a plane lies on none");
      v.grid = true;
      for (int a = 0; a < 3; ++a) v.ijk[a] = k[a] % stride - 1;
      v.f = sample(v.ijk[0], v.ijk[1], v.ijk[2]);
      v.in = v.f >= 0.0;
    }
    return verts.emplace(k, v).first->second;
  }

  int plane_sign(const VKey& k, int p) {
    if (std::find(k.begin(), k.end(), plane_support(p)) != k.end()) return 0;
    const double s = planes[std::size_t(p)].s(vertex(k).x);
    return std::abs(s) <= tol ? 0 : (s > 0 ? 1 : -1);
  }

  // The vertex where the edge a-b meets plane p: named by the two planes both ends lie on.
  VKey cut_vertex(const VKey& a, const VKey& b, int p) const {
    int common[3], n = 0;
    for (int s : a)
      if (std::find(b.begin(), b.end(), s) != b.end()) common[n++] = s;
    if (n < 2) throw Unfit("an edge whose ends share fewer than two planes");
    VKey k{common[0], common[1], plane_support(p)};
    std::sort(k.begin(), k.end());
    return k;
  }

  // Splits the piece by plane p into its parts s >= 0 and s <= 0, each with its face on p.
  void clip(const Piece& piece, int p, std::vector<Piece>& result) {
    std::map<VKey, int> sign;
    bool pos = false, neg = false;
    for (const Face& f : piece)
      for (const VKey& k : f.v) {
        auto [it, fresh] = sign.emplace(k, 0);
        if (fresh) it->second = plane_sign(k, p);
        pos = pos || it->second > 0;
        neg = neg || it->second < 0;
      }
    if (!pos || !neg) {
      Piece same = piece;
      for (Face& f : same) {
        bool all_on = true;
        for (const VKey& k : f.v) all_on = all_on && sign[k] == 0;
        if (all_on) f.plane = p;
      }
      if (pos || neg) result.push_back(same);
      return;
    }
    Piece plus, minus;
    std::vector<VKey> cap;
    for (const Face& f : piece) {
      Face P{f.support, f.plane, f.normal, {}}, M{f.support, f.plane, f.normal, {}};
      bool fp = false, fm = false;
      const std::size_t m = f.v.size();
      for (std::size_t i = 0; i < m; ++i) {
        const VKey &a = f.v[i], &b = f.v[(i + 1) % m];
        const int sa = sign[a], sb = sign[b];
        fp = fp || sa > 0;
        fm = fm || sa < 0;
        if (sa >= 0) P.v.push_back(a);
        if (sa <= 0) M.v.push_back(a);
        if (sa == 0) cap.push_back(a);
        if (sa * sb < 0) {
          const VKey c = cut_vertex(a, b, p);
          P.v.push_back(c);
          M.v.push_back(c);
          cap.push_back(c);
        }
      }
      if (fp && P.v.size() >= 3) plus.push_back(P);
      if (fm && M.v.size() >= 3) minus.push_back(M);
    }
    std::sort(cap.begin(), cap.end());
    cap.erase(std::unique(cap.begin(), cap.end()), cap.end());
    if (cap.size() >= 3) {
      const PlaneData& P = planes[std::size_t(p)];
      Vec3 e1, e2, c = Vec3::Zero();
      plane_frame(P.n, e1, e2);
      for (const VKey& k : cap) c += vertex(k).x;
      c /= double(cap.size());
      std::vector<std::pair<double, VKey>> by_angle;
      for (const VKey& k : cap) {
        const Vec3 r = vertex(k).x - c;
        by_angle.push_back({std::atan2(r.dot(e2), r.dot(e1)), k});
      }
      std::sort(by_angle.begin(), by_angle.end());
      Face up{plane_support(p), p, P.n, {}};
      for (const auto& [angle, k] : by_angle) up.v.push_back(k);   // counter-clockwise about +n
      Face down{plane_support(p), p, -P.n, std::vector<VKey>(up.v.rbegin(), up.v.rend())};
      minus.push_back(up);    // the part s <= 0 lies below: its outward normal is +n
      plus.push_back(down);
    }
    result.push_back(plus);
    result.push_back(minus);
  }

  // The crossings of plane p's contours with the edge lo -> hi (on p), named only if `name`.
  std::vector<Crossing> contour_crossings(const VKey& lo, const VKey& hi, int p, bool name) {
    const PlaneData& P = planes[std::size_t(p)];
    const Vec3 xl = vertex(lo).x, xh = vertex(hi).x;
    const P2 a = P.project(xl), b = P.project(xh);
    std::vector<Crossing> out_;
    for (int s : P.segments_near({std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)})) {
      const P2 c = P.q[std::size_t(s)], d = P.q[std::size_t(P.next[std::size_t(s)])];
      if (!crosses(c, d, a, b)) continue;
      const double ex = b.x - a.x, ey = b.y - a.y, gx = d.x - c.x, gy = d.y - c.y;
      const double den = ex * gy - ey * gx;
      const double acx = c.x - a.x, acy = c.y - a.y;
      Crossing x;
      x.t = den != 0 ? std::clamp((acx * gy - acy * gx) / den, 0.0, 1.0) : 0.5;
      x.sp = den != 0 ? std::clamp((acx * ey - acy * ex) / den, 0.0, 1.0) : 0.5;
      x.seg = s;
      if (den != 0) {   // t(shift) = t + (shift x g) / (e x g), shift x g = e g.y - e^2 g.x
        x.k1 = gy / den;
        x.k2 = -gx / den;
      }
      const Vec3 A = P.pts[std::size_t(s)], B = P.pts[std::size_t(P.next[std::size_t(s)])];
      x.x = x.sp == 1.0 ? B : A + x.sp * (B - A);   // at a contour point: that point exactly
      if (name) x.id = register_vertex({1, p, s, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]}, x.x, true);
      out_.push_back(x);
    }
    // Crossings at one point (a contour point on the edge) are ordered as the shift orders them.
    std::sort(out_.begin(), out_.end(), [](const Crossing& l, const Crossing& r) {
      if (std::abs(l.t - r.t) > 1e-13) return l.t < r.t;
      if (l.k1 != r.k1) return l.k1 < r.k1;
      if (l.k2 != r.k2) return l.k2 < r.k2;
      return l.seg < r.seg;
    });
    return out_;
  }

  // The zero set on edge a -> b of a face (on cutting plane face_plane, or -1), ordered from a.
  // On a face of plane p the crossings carry p's contour segments.
  std::vector<Crossing> edge_zero(const VKey& a, const VKey& b, int face_plane) {
    const bool forward = a < b;
    const VKey &lo = forward ? a : b, &hi = forward ? b : a;
    const std::array<int, 7> key{lo[0], lo[1], lo[2], hi[0], hi[1], hi[2], face_plane};
    auto it = edge_cache.find(key);
    if (it == edge_cache.end()) {
      const VertexInfo &L = vertex(lo), &H = vertex(hi);   // std::map: references stay valid
      std::vector<int> common;
      std::set_intersection(L.on.begin(), L.on.end(), H.on.begin(), H.on.end(), std::back_inserter(common));
      std::vector<Crossing> c;
      if (common.empty()) {
        if (L.in != H.in) {
          Crossing x;
          x.t = crossing_parameter(L.f, H.f, 0.0);
          if (L.grid && H.grid) {   // marching cubes' vertex on that grid edge
            int axis = 0;
            while (axis < 3 && L.ijk[axis] == H.ijk[axis]) ++axis;
            if (axis == 3 || H.ijk[axis] != L.ijk[axis] + 1) throw Unfit("a grid edge between samples that are not neighbours");
            x.id = mc_edge_key(g, L.ijk[0], L.ijk[1], L.ijk[2], axis);
            x.x = mc_edge_point(g, x.id);
          } else {
            x.x = L.x + x.t * (H.x - L.x);
            x.id = register_vertex({2, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2], 0, 0}, x.x, false);
          }
          c.push_back(x);
        }
      } else {
        c = contour_crossings(lo, hi, common[0], true);
        if (int(c.size() % 2) != int(L.in != H.in))
          throw Unfit("the contours of section " + std::to_string(common[0]) + " and the sides of their ends disagree on an edge");
        if (face_plane >= 0 && face_plane != common[0]) {
          const std::vector<Crossing> own = contour_crossings(lo, hi, face_plane, false);
          if (own.size() != c.size())
            throw Unfit("sections " + std::to_string(common[0]) + " and " + std::to_string(face_plane) +
                        " cross their common line at different points");
          for (std::size_t k = 0; k < c.size(); ++k) {
            c[k].seg = own[k].seg;
            c[k].sp = own[k].sp;
          }
        }
      }
      it = edge_cache.emplace(key, c).first;
    }
    std::vector<Crossing> c = it->second;
    if (!forward) {
      std::reverse(c.begin(), c.end());
      for (Crossing& x : c) x.t = 1.0 - x.t;
    }
    return c;
  }

  Vec3 id_position(Id id) const {
    return id >= patch_key(0) ? out->vertices[std::size_t(id - patch_key(0))] : mc_edge_point(g, id);
  }

  Vec3 face_centre(const Face& f) {
    std::vector<VKey> sorted = f.v;
    std::sort(sorted.begin(), sorted.end());
    Vec3 c = Vec3::Zero();
    for (const VKey& k : sorted) c += vertex(k).x;
    return c / double(sorted.size());
  }

  // A chord between two crossings on one edge would lie along that edge (on a plane, outside
  // its contours): it bends through a point inside the face instead, no deeper than keeps it
  // clear of the face's other chords (`others`, segments of the face): a chord that leaves the
  // same edge at a shallow angle passes close beside it, and a bend across it made the surface
  // cross itself.
  Id bend(Id a, Id b, const Face& f, const std::vector<std::pair<Id, Id>>& others) {
    std::vector<std::int64_t> na = name_of(a), nb = name_of(b);
    if (nb < na) {
      std::swap(na, nb);
      std::swap(a, b);
    }
    // Named by both crossings and by the face: the two faces beside a plane's edge bend the
    // same pair apart.
    std::vector<VKey> face = f.v;
    std::sort(face.begin(), face.end());
    std::vector<std::int64_t> key{3};
    key.insert(key.end(), na.begin(), na.end());
    key.insert(key.end(), nb.begin(), nb.end());
    for (const VKey& k : face) key.insert(key.end(), k.begin(), k.end());
    auto it = bends.find(key);
    if (it != bends.end()) return it->second;
    const Vec3 xa = id_position(a), xb = id_position(b), mid = 0.5 * (xa + xb), c = face_centre(f);
    const double to_centre = (c - mid).norm();
    double lambda = to_centre > 0 ? std::min(0.25, 0.5 * (xb - xa).norm() / to_centre) : 0.0;
    // In the face's plane, dropping the normal's largest axis (exact for a grid face).
    int drop = 0;
    f.normal.cwiseAbs().maxCoeff(&drop);
    auto flat = [drop](const Vec3& x) { return P2{x[(drop + 1) % 3], x[(drop + 2) % 3]}; };
    auto touch = [](P2 p, P2 q, P2 u, P2 v) {   // closed segments pq and uv meet
      return orient(p, q, u) * orient(p, q, v) <= 0 && orient(u, v, p) * orient(u, v, q) <= 0;
    };
    const P2 pa = flat(xa), pb = flat(xb);
    std::vector<std::pair<P2, P2>> obstacles;   // the chords not ending at a or b
    for (const auto& [u, v] : others)
      if (u != a && u != b && v != a && v != b) obstacles.push_back({flat(id_position(u)), flat(id_position(v))});
    auto clear = [&](const Vec3& m) {
      const P2 pm = flat(m);
      for (const auto& [pu, pv] : obstacles)
        if (touch(pa, pm, pu, pv) || touch(pm, pb, pu, pv)) return false;
      return true;
    };
    int halvings = 0;
    while (!clear(mid + lambda * (c - mid))) {
      if (++halvings > 40) throw Unfit("a face's chords lie too close to bend one between them");
      lambda *= 0.5;
    }
    const Id id = new_vertex(mid + lambda * (c - mid), key);
    bends.emplace(std::move(key), id);
    return id;
  }

  using Polyline = std::vector<Id>;   // from one crossing to another, or closed (front == back)

  // The zero set of a face of no cutting plane: its crossings paired along the boundary.
  void face_zero_set(const Face& f, std::vector<Polyline>& segments) {
    struct Event {
      Crossing c;
      int edge;
      bool in_after;
    };
    std::vector<Event> L;
    const std::size_t m = f.v.size();
    bool status = vertex(f.v[0]).in;
    bool all_grid = m == 4;
    for (std::size_t i = 0; i < m; ++i) {
      all_grid = all_grid && vertex(f.v[i]).grid;
      for (const Crossing& c : edge_zero(f.v[i], f.v[(i + 1) % m], -1)) {
        status = !status;
        L.push_back({c, int(i), status});
      }
      if (status != vertex(f.v[(i + 1) % m]).in) throw Unfit("a face's crossings do not match its corners");
    }
    if (L.empty()) return;
    bool join = false;
    if (all_grid && L.size() == 4) {
      // Marching cubes' rule for an ambiguous square, with its corner order and sum.
      const int a = f.support / stride, au = (a + 1) % 3, aw = (a + 2) % 3;
      int lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX};
      for (const VKey& k : f.v)
        for (int t = 0; t < 3; ++t) lo[t] = std::min(lo[t], vertex(k).ijk[t]);
      const int cu[4] = {0, 1, 1, 0}, cw[4] = {0, 0, 1, 1};
      double v[4];
      for (int k = 0; k < 4; ++k) {
        int s[3] = {lo[0], lo[1], lo[2]};
        s[au] += cu[k];
        s[aw] += cw[k];
        v[k] = sample(s[0], s[1], s[2]);
      }
      join = ((v[0] + v[1]) + (v[2] + v[3])) * 0.25 >= 0.0;
    }
    const std::size_t n = L.size();
    std::vector<std::pair<const Event*, const Event*>> pairs;
    for (std::size_t k = 0; k < n; ++k) {
      const Event &e = L[k], &e1 = L[(k + 1) % n];
      if (join ? e.in_after : !e.in_after) continue;
      pairs.push_back(join ? std::make_pair(&e1, &e) : std::make_pair(&e, &e1));
    }
    // The straight chords first, then each bend clear of them and of the bends before it, the
    // longest first: a pair that lies within another one's span on their edge bends inside
    // that one's bend.
    std::vector<std::pair<Id, Id>> chords;
    std::vector<std::size_t> bent;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (pairs[k].first->edge != pairs[k].second->edge) chords.push_back({pairs[k].first->c.id, pairs[k].second->c.id});
      else bent.push_back(k);
    auto span = [&](std::size_t k) { return (id_position(pairs[k].second->c.id) - id_position(pairs[k].first->c.id)).norm(); };
    std::sort(bent.begin(), bent.end(), [&](std::size_t x, std::size_t y) {
      const double sx = span(x), sy = span(y);
      return sx != sy ? sx > sy : x < y;
    });
    std::vector<Id> apex(pairs.size(), -1);
    for (std::size_t k : bent) {
      const Id a = pairs[k].first->c.id, b = pairs[k].second->c.id;
      apex[k] = bend(a, b, f, chords);
      chords.push_back({a, apex[k]});
      chords.push_back({apex[k], b});
    }
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      Polyline s{pairs[k].first->c.id};
      if (apex[k] >= 0) s.push_back(apex[k]);
      s.push_back(pairs[k].second->c.id);
      segments.push_back(s);
    }
  }

  // The zero set of a face on plane p: p's contours clipped to the face, inside on the right
  // seen from outside.
  void cap_zero_set(const Face& f, std::vector<Polyline>& segments) {
    const int p = f.plane;
    const PlaneData& P = planes[std::size_t(p)];
    const std::size_t m = f.v.size();
    std::vector<P2> poly(m);
    P2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (std::size_t i = 0; i < m; ++i) {
      poly[i] = P.project(vertex(f.v[i]).x);
      lo = {std::min(lo.x, poly[i].x), std::min(lo.y, poly[i].y)};
      hi = {std::max(hi.x, poly[i].x), std::max(hi.y, poly[i].y)};
    }
    auto inside_face = [&](int point) {
      int side = 0;
      for (std::size_t i = 0; i < m; ++i) {
        const P2 a = poly[i], b = poly[(i + 1) % m];
        if (a.x == b.x && a.y == b.y) continue;
        const int s = side_of_line(a, b, P.q[std::size_t(point)]);
        if (side == 0) side = s;
        if (s != side) return false;
      }
      return side != 0;
    };
    // Per contour segment its crossings with the face's edges: a segment meets a convex face in
    // one interval, so it enters at most once and then leaves at most once.
    double area = 0.0;
    for (std::size_t i = 0; i < m; ++i) area += poly[i].x * poly[(i + 1) % m].y - poly[(i + 1) % m].x * poly[i].y;
    const int inner = area > 0 ? 1 : -1;
    std::map<int, std::vector<Crossing>> on_segment;
    for (std::size_t i = 0; i < m; ++i)
      for (Crossing c : edge_zero(f.v[i], f.v[(i + 1) % m], p)) {
        c.entering = side_of_line(poly[i], poly[(i + 1) % m], P.q[std::size_t(P.next[std::size_t(c.seg)])]) == inner;
        on_segment[c.seg].push_back(c);
      }
    struct Run {
      int seg;
      Id from, to;   // -1: the segment's start / end point
      bool used = false;
    };
    std::vector<Run> runs;
    std::map<int, std::size_t> starting;   // segment -> its run from its start point
    for (int s : P.segments_near(lo, hi)) {
      std::vector<Crossing>& cs = on_segment[s];
      std::sort(cs.begin(), cs.end(), [](const Crossing& a, const Crossing& b) { return a.entering > b.entering; });
      bool in = inside_face(s);
      const bool fits = cs.size() <= 2 && (cs.empty() || cs[0].entering != in) && (cs.size() < 2 || !cs[1].entering);
      if (!fits) throw Unfit("a contour segment meets a face in more than one piece");
      Id from = -1;
      for (const Crossing& c : cs) {
        if (in) {
          if (from == -1) starting[s] = runs.size();
          runs.push_back({s, from, c.id});
        } else {
          from = c.id;
        }
        in = !in;
      }
      if (in) {
        if (from == -1) starting[s] = runs.size();
        runs.push_back({s, from, -1});
      }
      if (in != inside_face(P.next[std::size_t(s)])) throw Unfit("a contour's crossings with a face do not match its points");
    }
    auto cvert = [&](int point) { return register_vertex({4, p, point, 0, 0, 0, 0, 0, 0}, P.pts[std::size_t(point)], true); };
    auto orient_and_push = [&](Polyline line, int first_seg) {
      const Vec3 d = P.pts[std::size_t(P.next[std::size_t(first_seg)])] - P.pts[std::size_t(first_seg)];
      if (P.inward[std::size_t(first_seg)].dot(d.cross(f.normal)) < 0) std::reverse(line.begin(), line.end());
      segments.push_back(line);
    };
    auto follow = [&](std::size_t r, Polyline& line, bool closed) {
      while (true) {
        runs[r].used = true;
        if (runs[r].to != -1) {
          line.push_back(runs[r].to);
          return;
        }
        const int nxt = P.next[std::size_t(runs[r].seg)];
        auto it = starting.find(nxt);
        if (it == starting.end()) throw Unfit("a contour leaves a face where it does not cross it");
        if (runs[it->second].used) {   // back to the start: a closed contour inside the face
          if (!closed) throw Unfit("a contour inside a face runs into itself");
          line.push_back(line.front());
          return;
        }
        line.push_back(cvert(nxt));
        r = it->second;
      }
    };
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (runs[r].from != -1) {
        Polyline line{runs[r].from};
        follow(r, line, false);
        orient_and_push(line, runs[r].seg);
      }
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (!runs[r].used) {
        Polyline line{cvert(runs[r].seg)};
        follow(r, line, true);
        if (line.front() != line.back()) throw Unfit("an open contour inside a face");
        orient_and_push(line, runs[r].seg);
      }
  }

  void mesh_cube(int i, int j, int k, const std::vector<int>& ps) {
    cube_planes = ps;
    verts.clear();
    edge_cache.clear();
    Piece box;
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        const int cu[4] = {0, 1, 1, 0}, cw[4] = {0, 0, 1, 1};
        Face f;
        const int lower[3] = {i, j, k};
        f.support = grid_support(a, lower[a] + side);
        f.normal = Vec3::Unit(a) * (side ? 1.0 : -1.0);
        for (int c = 0; c < 4; ++c) {
          int idx[3] = {i, j, k};
          idx[a] += side;
          idx[u] += cu[c];
          idx[w] += cw[c];
          f.v.push_back({grid_support(0, idx[0]), grid_support(1, idx[1]), grid_support(2, idx[2])});
        }
        if (!side) std::reverse(f.v.begin(), f.v.end());
        box.push_back(f);
      }
    std::vector<Piece> pieces{box};
    for (int p : ps) {
      std::vector<Piece> next;
      for (const Piece& piece : pieces) clip(piece, p, next);
      pieces.swap(next);
    }
    for (const Piece& piece : pieces) mesh_piece(piece);
  }

  void mesh_piece(const Piece& piece) {
    std::vector<Polyline> segments;
    std::vector<int> segment_face;
    for (const Face& f : piece) {
      if (f.plane >= 0) cap_zero_set(f, segments);
      else face_zero_set(f, segments);
      segment_face.resize(segments.size(), int(&f - piece.data()));
    }
    if (segments.empty()) return;
    Vec3 centre = Vec3::Zero();
    int count = 0;
    for (const Face& f : piece)
      for (const VKey& k : f.v) {
        centre += vertex(k).x;
        ++count;
      }
    centre /= double(count);
    // Loops, with the faces each loop vertex lies on (a crossing: both segments' faces).
    struct Loop {
      std::vector<Id> v;
      std::vector<std::vector<int>> faces;
    };
    std::vector<Loop> loops;
    auto append = [&](Loop& loop, std::size_t s) {   // the last point starts the next segment
      for (std::size_t k = 0; k + 1 < segments[s].size(); ++k) {
        loop.v.push_back(segments[s][k]);
        loop.faces.push_back({segment_face[s]});
      }
    };
    std::map<Id, std::size_t> from;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      const Polyline& l = segments[s];
      if (l.front() == l.back()) {
        Loop loop;
        append(loop, s);
        loops.push_back(loop);
        continue;
      }
      if (!from.emplace(l.front(), s).second) throw Unfit("two zero-set pieces leave one crossing");
    }
    std::vector<char> used(segments.size(), 0);
    for (std::size_t s = 0; s < segments.size(); ++s) {
      if (used[s] || segments[s].front() == segments[s].back()) continue;
      Loop loop;
      std::vector<std::size_t> starts;   // where each segment begins in the loop, and its segment
      std::vector<std::size_t> which;
      std::size_t c = s;
      while (!used[c]) {
        used[c] = 1;
        starts.push_back(loop.v.size());
        which.push_back(c);
        append(loop, c);
        auto it = from.find(segments[c].back());
        if (it == from.end()) throw Unfit("a zero-set loop in a piece does not close");
        c = it->second;
      }
      if (c != s) throw Unfit("zero-set pieces in a piece meet wrongly");
      // A segment's first point is also the previous segment's last: on both faces.
      for (std::size_t k = 0; k < starts.size(); ++k)
        loop.faces[starts[k]].push_back(segment_face[which[(k + starts.size() - 1) % starts.size()]]);
      loops.push_back(loop);
    }
    auto share_face = [](const std::vector<int>& a, const std::vector<int>& b, const std::vector<int>* c = nullptr) {
      for (int f : a)
        if (std::find(b.begin(), b.end(), f) != b.end() && (!c || std::find(c->begin(), c->end(), f) != c->end())) return true;
      return false;
    };
    // Each loop's ways to be meshed, the first preferred: triangles and quadrilaterals as
    // marching cubes makes them, where no triangle would lie in a face of the piece (the piece
    // beside it could put one there too) and no diagonal runs along one; after them (or alone),
    // fans around a point inside the piece. A triangle is three loop vertices, or two and the
    // fan's apex (kApex).
    constexpr Id kApex = std::numeric_limits<Id>::min();
    struct Way {
      std::vector<std::array<Id, 3>> triangles;
      Vec3 apex = Vec3::Zero();
    };
    std::vector<std::vector<Way>> ways(loops.size());
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const std::vector<Id>& v = loops[l].v;
      const auto& F = loops[l].faces;
      if (v.size() < 2) throw Unfit("a degenerate zero-set loop");
      if (v.size() == 3 && !share_face(F[0], F[1], &F[2])) ways[l].push_back({{{v[0], v[1], v[2]}}, {}});
      if (v.size() == 4) {
        const bool d02 = !share_face(F[0], F[2]), d13 = !share_face(F[1], F[3]);
        const bool shorter02 = (id_position(v[0]) - id_position(v[2])).squaredNorm() <=
                               (id_position(v[1]) - id_position(v[3])).squaredNorm();
        const int first = d02 && (!d13 || shorter02) ? 0 : 1;
        for (int a : {first, 1 - first})
          if (a == 0 ? d02 : d13)
            ways[l].push_back({{{v[std::size_t(a)], v[std::size_t(a + 1)], v[std::size_t(a + 2)]},
                                {v[std::size_t(a)], v[std::size_t(a + 2)], v[std::size_t((a + 3) % 4)]}}, {}});
      }
      Vec3 mean = Vec3::Zero();
      for (Id x : v) mean += id_position(x);
      mean /= double(v.size());
      for (const auto& [m, c] : {std::pair{0.98, 0.02}, {1.0, 0.0}, {0.8, 0.2}, {0.5, 0.5}}) {   // towards the centre
        Way fan;
        fan.apex = m * mean + c * centre;
        for (std::size_t a = 0; a < v.size(); ++a) fan.triangles.push_back({kApex, v[a], v[(a + 1) % v.size()]});
        ways[l].push_back(fan);
      }
    }
    // Loops of one piece are meshed apart, so where two pass close by their triangles can cross
    // (exact test): then another way is taken for one of them, the first that crosses no other.
    std::vector<std::size_t> way(loops.size(), 0);
    if (loops.size() > 1) {
      using K3 = CGAL::Exact_predicates_inexact_constructions_kernel;
      auto triangle = [&](std::size_t l, std::size_t w, const std::array<Id, 3>& t) {
        K3::Point_3 p[3];
        for (int c = 0; c < 3; ++c) {
          const Vec3 x = t[std::size_t(c)] == kApex ? ways[l][w].apex : id_position(t[std::size_t(c)]);
          p[c] = K3::Point_3(x[0], x[1], x[2]);
        }
        return K3::Triangle_3(p[0], p[1], p[2]);
      };
      auto cross = [&](std::size_t l, std::size_t wl, std::size_t m) {
        for (const auto& a : ways[l][wl].triangles) {
          const K3::Triangle_3 ta = triangle(l, wl, a);
          if (ta.is_degenerate()) continue;
          for (const auto& b : ways[m][way[m]].triangles) {
            const K3::Triangle_3 tb = triangle(m, way[m], b);
            if (!tb.is_degenerate() && CGAL::do_intersect(ta, tb)) return true;
          }
        }
        return false;
      };
      auto crosses_any = [&](std::size_t l, std::size_t wl) {
        for (std::size_t m = 0; m < loops.size(); ++m)
          if (m != l && cross(l, wl, m)) return true;
        return false;
      };
      for (std::size_t l = 0; l < loops.size(); ++l) {
        if (!crosses_any(l, way[l])) continue;
        for (std::size_t w = 0; w < ways[l].size(); ++w)
          if (w != way[l] && !crosses_any(l, w)) {
            way[l] = w;
            break;
          }
      }
    }
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const Way& w = ways[l][way[l]];
      const Id apex = w.triangles.front()[0] == kApex ? new_vertex(w.apex) : kApex;
      for (std::array<Id, 3> t : w.triangles) {
        if (t[0] == kApex) t[0] = apex;
        out->triangles.push_back(t);
      }
    }
  }


};

// A contour point on a grid line or on another plane's line is also a crossing there: two
// vertices at one place (up to rounding). Each such edge is collapsed where the two vertices'
// common neighbours are just the two triangles' third vertices (so the mesh stays a manifold);
// its two triangles go. contour: per vertex, on a contour (the kept vertex inherits it).
// Faces removed are marked -1.
void collapse_short_edges(TriangleMesh& m, std::vector<char>& contour, double tol) {
  const int nv = int(m.V.rows());
  std::vector<std::vector<int>> faces_of(static_cast<std::size_t>(nv));
  std::vector<std::pair<int, int>> shorts;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.F(f, c), b = m.F(f, (c + 1) % 3);
      faces_of[std::size_t(a)].push_back(f);
      if (a < b && (m.V.row(a) - m.V.row(b)).cwiseAbs().maxCoeff() <= tol) shorts.push_back({a, b});
    }
  std::vector<char> gone(std::size_t(nv), 0);
  for (const auto& ab : shorts) {
    const int a = ab.first, b = ab.second;
    if (gone[std::size_t(a)] || gone[std::size_t(b)]) continue;
    std::vector<int> both, na, nb;
    for (int f : faces_of[std::size_t(a)]) {
      if (m.F(f, 0) < 0) continue;
      bool has_b = false;
      for (int c = 0; c < 3; ++c) {
        has_b = has_b || m.F(f, c) == b;
        if (m.F(f, c) != a) na.push_back(m.F(f, c));
      }
      if (has_b) both.push_back(f);
    }
    for (int f : faces_of[std::size_t(b)])
      if (m.F(f, 0) >= 0)
        for (int c = 0; c < 3; ++c)
          if (m.F(f, c) != b) nb.push_back(m.F(f, c));
    if (both.size() != 2) continue;
    std::sort(na.begin(), na.end());
    na.erase(std::unique(na.begin(), na.end()), na.end());
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    std::vector<int> common, opposite;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    for (int f : both)
      for (int c = 0; c < 3; ++c)
        if (m.F(f, c) != a && m.F(f, c) != b) opposite.push_back(m.F(f, c));
    std::sort(opposite.begin(), opposite.end());
    common.erase(std::remove_if(common.begin(), common.end(), [&](int v) { return v == a || v == b; }), common.end());
    if (common != opposite || opposite.size() != 2 || opposite[0] == opposite[1]) continue;
    for (int f : both) m.F.row(f).setConstant(-1);
    for (int f : faces_of[std::size_t(b)]) {
      if (m.F(f, 0) < 0) continue;
      for (int c = 0; c < 3; ++c)
        if (m.F(f, c) == b) m.F(f, c) = a;
      faces_of[std::size_t(a)].push_back(f);
    }
    if (contour[std::size_t(b)]) contour[std::size_t(a)] = 1;
    gone[std::size_t(b)] = 1;
  }
}

// Closed and consistently oriented: every directed edge once, and its reverse once.
bool closed_oriented(const TriangleMesh& m) {
  std::vector<std::pair<int, int>> e;
  e.reserve(std::size_t(m.F.rows()) * 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) e.push_back({m.F(f, c), m.F(f, (c + 1) % 3)});
  std::sort(e.begin(), e.end());
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (k + 1 < e.size() && e[k + 1] == e[k]) return false;
    if (!std::binary_search(e.begin(), e.end(), std::make_pair(e[k].second, e[k].first))) return false;
  }
  return true;
}

}  // namespace

TriangleMesh conforming_extraction_3(const Sections<3>& S, const Grid<3>& g, bool keep_unsupported, const WarningCallback& warn,
                                     ConformingStats* stats, int threads) {
  ConformingStats local;
  ConformingStats& st = stats ? *stats : local;
  CubePatch patch;
  std::vector<char> contour;
  try {
    Sections<3> met = S;
    const auto [moved, largest_move] = meet_on_common_lines(met, 2.0 * g.spacing, 1e-9 * g.spacing);
    std::vector<Hyperplane<3>> hyperplanes;
    for (const auto& sec : met.sections) hyperplanes.push_back(sec.hyperplane());
    std::vector<PlaneData> planes;
    for (std::size_t p = 0; p < met.sections.size(); ++p) planes.push_back(plane_data(met, hyperplanes, p, g));
    // The cubes in z order, in as many runs as threads (at most 8; one below 4096 cubes); their
    // patches joined by name.
    const std::vector<Id> cubes = Extractor(g, planes).cubes_to_mesh();
    st.cut_cubes = std::int64_t(cubes.size());
    const std::size_t parts = cubes.size() < 4096 ? 1 : std::min<std::size_t>(8, std::size_t(thread_count(threads)));
    std::vector<Extractor> E;
    for (std::size_t t = 0; t < parts; ++t) E.emplace_back(g, planes);
    std::vector<std::exception_ptr> errors(parts);
    auto work = [&](std::size_t t) {
      try {
        E[t].run(cubes, cubes.size() * t / parts, cubes.size() * (t + 1) / parts);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < parts; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
    std::map<std::vector<std::int64_t>, Id> joined;   // name -> vertex of the joined patch
    for (Extractor& part : E) {
      std::vector<Id> to(part.patch.vertices.size());
      for (std::size_t v = 0; v < to.size(); ++v) {
        const std::vector<std::int64_t>& n = part.name[v];
        auto it = n.empty() ? joined.end() : joined.find(n);
        if (it == joined.end()) {
          to[v] = Id(patch.vertices.size());
          patch.vertices.push_back(part.patch.vertices[v]);
          contour.push_back(part.on_contour[v]);
          if (!n.empty()) joined.emplace(n, to[v]);
        } else {
          to[v] = it->second;
          if (part.on_contour[v]) contour[std::size_t(to[v])] = 1;
        }
      }
      for (auto t : part.patch.triangles) {
        for (Id& k : t)
          if (k >= patch_key(0)) k = patch_key(to[std::size_t(k - patch_key(0))]);
        patch.triangles.push_back(t);
      }
      patch.cubes.insert(patch.cubes.end(), part.patch.cubes.begin(), part.patch.cubes.end());
    }
    // Moves within 1e-5 of the grid's diagonal (ten times the default on-plane tolerance) are the
    // data's own rounding, or repeated points counted once: not worth a word.
    const double quiet = 1e-5 * g.spacing * (g.size - Grid<3>::Index::Ones()).cast<double>().norm();
    if (moved && warn && largest_move > quiet) {
      std::ostringstream m;
      m << "contours of different sections cross their common lines at points up to " << largest_move
        << " apart: the surface passes halfway between them there (" << moved
        << " places); elsewhere it holds every contour exactly";
      warn(m.str());
    }
  } catch (const Unfit& e) {
    st.fell_back = true;
    if (warn) warn(std::string("the surface cannot hold the contours exactly (") + e.what() + "); it was extracted by marching cubes instead");
    return marching_cubes(g, 0.0, threads);
  }
  TriangleMesh m = marching_cubes(g, 0.0, patch, threads);
  // Per mesh vertex: on a contour (patch vertices come last).
  const Eigen::Index first_patch = m.V.rows() - Eigen::Index(patch.vertices.size());
  std::vector<char> on_contour(std::size_t(m.V.rows()), 0);
  std::copy(contour.begin(), contour.end(), on_contour.begin() + first_patch);
  collapse_short_edges(m, on_contour, 1e-12 * g.spacing);
  {
    Eigen::Index kept = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      if (m.F(f, 0) >= 0) m.F.row(kept++) = m.F.row(f);
    m.F.conservativeResize(kept, 3);
  }
  if (!closed_oriented(m)) {
    st.fell_back = true;
    if (warn) warn("the surface that holds the contours exactly came out open; it was extracted by marching cubes instead");
    return marching_cubes(g, 0.0, threads);
  }
  // Components through no contour: the data do not support them.
  const std::vector<int> component = vertex_components(m);
  std::vector<char> supported(component.size(), 0), is_root(component.size(), 0);
  for (std::size_t v = 0; v < on_contour.size(); ++v)
    if (on_contour[v]) supported[std::size_t(component[v])] = 1;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) is_root[std::size_t(component[std::size_t(m.F(f, 0))])] = 1;
  for (std::size_t v = 0; v < component.size(); ++v)
    if (is_root[v] && !supported[v]) ++st.unsupported;
  if (st.unsupported > 0 && !keep_unsupported && warn)
    warn(std::to_string(st.unsupported) + " component(s) of the surface pass through no contour, so no section supports them: dropped "
         "(keep_unsupported keeps them)");
  // The kept triangles and the vertices they use (collapsed ones are left out).
  std::vector<int> remap(component.size(), -1);
  TriangleMesh r;
  std::vector<Eigen::Index> faces;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (keep_unsupported || supported[std::size_t(component[std::size_t(m.F(f, 0))])]) faces.push_back(f);
  int nv = 0;
  for (Eigen::Index f : faces)
    for (int c = 0; c < 3; ++c)
      if (remap[std::size_t(m.F(f, c))] < 0) remap[std::size_t(m.F(f, c))] = nv++;
  r.V.resize(nv, 3);
  r.N.resize(nv, 3);
  r.F.resize(Eigen::Index(faces.size()), 3);
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] >= 0) {
      r.V.row(remap[v]) = m.V.row(Eigen::Index(v));
      r.N.row(remap[v]) = m.N.row(Eigen::Index(v));
    }
  for (std::size_t a = 0; a < faces.size(); ++a)
    for (int c = 0; c < 3; ++c) r.F(Eigen::Index(a), c) = remap[std::size_t(m.F(faces[a], c))];
  return r;
}

}  // namespace xsr
