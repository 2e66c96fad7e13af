#include "xsr/extract/marching_cubes.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <utility>
#include <vector>
#include "xsr/core/error.h"
#include "xsr/extract/marching_squares.h"

using namespace xsr;

namespace {

using V3 = Eigen::Vector3d;

Grid<3> sample(const V3& lo, double h, const Eigen::Vector3i& n, const std::function<double(const V3&)>& f) {
  Grid<3> g;
  g.origin = lo;
  g.spacing = h;
  g.size = n;
  g.store_all();
  for (std::int64_t s = 0; s < g.count(); ++s) g.set(s, f(g.point(s)));
  return g;
}

Grid<3> cube_grid(double lo, double hi, int n, const std::function<double(const V3&)>& f) {
  return sample(V3::Constant(lo), (hi - lo) / (n - 1), Eigen::Vector3i::Constant(n), f);
}

struct Topology {
  bool closed = false;  // every directed edge once, its reverse once; no degenerate triangle
  bool vertex_manifold = false;  // the triangles around each vertex form one cycle
  bool all_used = false;
  long euler = 0;
  int components = 0;
};

Topology topology(const TriangleMesh& m) {
  Topology t;
  const int nv = int(m.V.rows()), nf = int(m.F.rows());
  std::map<std::pair<int, int>, int> directed;
  bool ok = m.N.rows() == m.V.rows();
  std::vector<int> used(nv, 0);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.F(f, c), b = m.F(f, (c + 1) % 3);
      if (a < 0 || a >= nv || b < 0 || b >= nv || a == b) return t;
      ++directed[{a, b}];
      ++used[a];
    }
  for (const auto& [e, n] : directed) {
    const auto r = directed.find({e.second, e.first});
    ok = ok && n == 1 && r != directed.end() && r->second == 1;
  }
  t.closed = ok;
  t.all_used = std::all_of(used.begin(), used.end(), [](int u) { return u > 0; });
  t.euler = long(nv) - long(directed.size() / 2) + long(nf);

  // Link of each vertex: triangle (v, a, b) maps a -> b; one cycle through all of them.
  std::vector<std::map<int, int>> link(nv);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) link[m.F(f, c)][m.F(f, (c + 1) % 3)] = m.F(f, (c + 2) % 3);
  t.vertex_manifold = ok;
  for (int v = 0; v < nv && t.vertex_manifold; ++v) {
    if (link[v].empty()) continue;
    int a = link[v].begin()->first, steps = 0;
    do {
      const auto it = link[v].find(a);
      if (it == link[v].end()) break;
      a = it->second;
      ++steps;
    } while (a != link[v].begin()->first && steps <= int(link[v].size()));
    t.vertex_manifold = steps == int(link[v].size()) && a == link[v].begin()->first;
  }

  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (int f = 0; f < nf; ++f)
    for (int c = 1; c < 3; ++c) parent[find(m.F(f, c))] = find(m.F(f, 0));
  for (int v = 0; v < nv; ++v) t.components += find(v) == v && used[v] > 0;
  return t;
}

// Divergence theorem: the signed volume of a closed, outward oriented mesh.
double volume(const TriangleMesh& m) {
  double v = 0;
  for (int f = 0; f < m.F.rows(); ++f)
    v += V3(m.V.row(m.F(f, 0))).dot(V3(m.V.row(m.F(f, 1))).cross(V3(m.V.row(m.F(f, 2)))));
  return v / 6;
}

// Generalised winding number (solid angles, Van Oosterom & Strackee): 1 inside an outward
// oriented closed mesh, 0 outside.
double winding(const TriangleMesh& m, const V3& p) {
  double w = 0;
  for (int f = 0; f < m.F.rows(); ++f) {
    const V3 a = V3(m.V.row(m.F(f, 0))) - p, b = V3(m.V.row(m.F(f, 1))) - p, c = V3(m.V.row(m.F(f, 2))) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    w += 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return w / (4 * M_PI);
}

// Samples (every `stride`-th) must have winding number 1 when f >= iso and 0 otherwise.
int misclassified(const Grid<3>& g, const TriangleMesh& m, std::int64_t stride = 1, double iso = 0) {
  int wrong = 0;
  for (std::int64_t s = 0; s < g.count(); s += stride) {
    const double w = winding(m, g.point(s));
    const double expect = g.value(std::int64_t(s)) >= iso ? 1.0 : 0.0;
    if (std::abs(w - expect) > 1e-6) ++wrong;
  }
  return wrong;
}

bool unit_normals(const TriangleMesh& m) {
  for (int v = 0; v < m.N.rows(); ++v)
    if (std::abs(m.N.row(v).norm() - 1) > 1e-9) return false;
  return m.N.rows() == m.V.rows();
}

// The vertex normal agrees with the area-weighted normal of the triangles around it.
int normals_against_faces(const TriangleMesh& m) {
  Eigen::MatrixXd fn = Eigen::MatrixXd::Zero(m.V.rows(), 3);
  for (int f = 0; f < m.F.rows(); ++f) {
    const V3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const V3 n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) fn.row(m.F(f, k)) += n.transpose();
  }
  int bad = 0;
  for (int v = 0; v < m.V.rows(); ++v) bad += fn.row(v).dot(m.N.row(v)) <= 0;
  return bad;
}

// A vertex welded by grid edge lies on a grid line: two coordinates are sample coordinates.
bool on_grid_line(const Grid<3>& g, const V3& p) {
  int on = 0;
  for (int a = 0; a < 3; ++a) {
    const double s = (p[a] - g.origin[a]) / g.spacing;
    on += std::abs(s - std::round(s)) < 1e-9;
  }
  return on >= 2;
}

}  // namespace

TEST_CASE("marching_cubes: sphere is closed, genus 0, volume within the shell bound, normals outward") {
  const double R = 0.7;
  const Grid<3> g = cube_grid(-1, 1, 48, [&](const V3& p) { return R - p.norm(); });
  const TriangleMesh m = marching_cubes(g);
  const Topology t = topology(m);
  CHECK(t.closed);
  CHECK(t.vertex_manifold);
  CHECK(t.all_used);
  CHECK(t.euler == 2);
  CHECK(t.components == 1);
  // Shell bound (h = spacing): f = R - |x| is concave, so the linear root on an edge has
  // f >= 0 and every vertex, hence (by convexity of the ball) every triangle, is inside the
  // ball: V <= 4/3 pi R^3. Along an edge within h of the sphere |f''| <= 1/(R - h), so edge
  // vertices are at most delta = h^2 / (8 (R - h)) deep. Any triangle point is a convex
  // combination of vertices of one cube (diameter sqrt(3) h): |sum l_i v_i|^2 >=
  // min |v_i|^2 - sum_{i<j} l_i l_j |v_i - v_j|^2 >= (R - delta)^2 - 3h^2/2. So the surface
  // lies in the shell [r_min, R] and encloses the inner ball.
  const double h = g.spacing, delta = h * h / (8 * (R - h));
  const double rmin = std::sqrt((R - delta) * (R - delta) - 1.5 * h * h), rmax = R + 2 * crossing_margin * h;
  const double vol = volume(m);
  CHECK(vol <= 4.0 / 3 * M_PI * rmax * rmax * rmax);
  CHECK(vol >= 4.0 / 3 * M_PI * rmin * rmin * rmin);
  CHECK(1 - std::pow(rmin / R, 3) < 0.012);  // the bound itself: about 1.1 % here
  int off_shell = 0, on_line = 0, inward = 0;
  for (int v = 0; v < m.V.rows(); ++v) {
    const V3 p = m.V.row(v);
    if (on_grid_line(g, p)) {
      ++on_line;
      off_shell += p.norm() > rmax || p.norm() < R - delta;  // edge vertices: interpolation error only
    } else {
      off_shell += p.norm() > rmax || p.norm() < rmin;
    }
    inward += V3(m.N.row(v)).dot(p.normalized()) <= 0.9;
  }
  CHECK(off_shell == 0);
  CHECK(on_line > 0.6 * m.V.rows());  // the rest are the centres of fanned polygons
  CHECK(inward == 0);
  CHECK(unit_normals(m));
  CHECK(normals_against_faces(m) == 0);
  CHECK(misclassified(g, m, 97) == 0);
}

TEST_CASE("marching_cubes: torus has Euler characteristic 0 and the right volume") {
  const double R0 = 0.6, r = 0.25;
  const Grid<3> g = sample(V3(-0.95, -0.95, -0.35), 1.9 / 63, Eigen::Vector3i(64, 64, 24), [&](const V3& p) {
    return r - std::hypot(std::hypot(p[0], p[1]) - R0, p[2]);
  });
  const TriangleMesh m = marching_cubes(g);
  const Topology t = topology(m);
  CHECK(t.closed);
  CHECK(t.vertex_manifold);
  CHECK(t.euler == 0);
  CHECK(t.components == 1);
  // The surface stays within w = delta + 3h^2/(4 (r - h)) of the torus (the sphere's shell
  // argument with the tube radius r as the smallest radius of curvature), so
  // |V - V0| <= area * w.
  const double h = g.spacing;
  const double w = h * h / (8 * (r - h)) + 0.75 * h * h / (r - h);
  const double exact = 2 * M_PI * M_PI * R0 * r * r, area = 4 * M_PI * M_PI * R0 * r;
  CHECK(std::abs(volume(m) - exact) <= area * w);
  // That band bound is about 2.9 % here. The error actually behaves as C * area * h^2 / r:
  // C measured 0.2 for the sphere above (its rigorous shell bound is C ~ 0.8) and 0.1 for this
  // torus (the saddle side bulges out and partly cancels); C = 0.3 is safe and makes 0.9 %.
  CHECK(std::abs(volume(m) - exact) <= 0.3 * area * h * h / r);
  CHECK(0.3 * area * h * h / r < 0.01 * exact);
  CHECK(unit_normals(m));
  CHECK(normals_against_faces(m) == 0);
  CHECK(misclassified(g, m, 331) == 0);
}

TEST_CASE("marching_cubes: two spheres, apart, nearly touching and touching at a sample") {
  // x samples at odd multiples of h/2 (even count) or at multiples of h (odd count).
  const double h = 0.0625, R = 0.4;  // binary h: the touching sample is exactly at x = 0
  auto two = [&](double gap, int nx) {
    const double c = R + gap / 2;
    return sample(V3(-(nx - 1) * h / 2, -0.5, -0.5), h, Eigen::Vector3i(nx, 17, 17), [=](const V3& p) {
      return std::max(R - (p - V3(c, 0, 0)).norm(), R - (p + V3(c, 0, 0)).norm());
    });
  };
  struct Case {
    const char* name;
    double gap;
    int nx, components;
  };
  for (const Case& k : {Case{"apart", 2.5 * h, 40, 2},
                        Case{"nearly touching: the gap falls between two sample planes", 0.3 * h, 40, 1},
                        Case{"touching at one sample", 0.0, 41, 1}}) {
    CAPTURE(k.name);
    const Grid<3> g = two(k.gap, k.nx);
    const TriangleMesh m = marching_cubes(g);
    const Topology t = topology(m);
    CHECK(t.closed);
    CHECK(t.vertex_manifold);
    CHECK(t.components == k.components);
    CHECK(t.euler == 2 * k.components);  // genus 0 pieces
    CHECK(unit_normals(m));
    CHECK(misclassified(g, m, 53) == 0);
    // Near the contact: every sample within 2h of the origin.
    int wrong = 0;
    for (std::int64_t s = 0; s < g.count(); ++s)
      if (g.point(s).norm() < 2 * h) wrong += std::abs(winding(m, g.point(s)) - (g.value(std::int64_t(s)) >= 0)) > 1e-6;
    CHECK(wrong == 0);
  }
}

TEST_CASE("marching_cubes: fields touching the grid border are capped there") {
  SUBCASE("the whole grid is inside: a box") {
    const Grid<3> g = cube_grid(0, 1, 6, [](const V3&) { return 1.0; });
    const TriangleMesh m = marching_cubes(g);
    const Topology t = topology(m);
    CHECK(t.closed);
    CHECK(t.euler == 2);
    const double side = 1 + 2 * crossing_margin * g.spacing;
    CHECK(volume(m) == doctest::Approx(side * side * side).epsilon(1e-12));
    CHECK(normals_against_faces(m) == 0);
    CHECK(misclassified(g, m) == 0);
  }
  SUBCASE("a half space z <= 0.3: linear along edges, so the volume is exact") {
    const Grid<3> g = cube_grid(-1, 1, 11, [](const V3& p) { return 0.3 - p[2]; });
    const TriangleMesh m = marching_cubes(g);
    const Topology t = topology(m);
    CHECK(t.closed);
    CHECK(t.vertex_manifold);
    CHECK(t.euler == 2);
    const double e = crossing_margin * g.spacing;
    // Exact up to the cap's margin e (the cap meets the plane with an e-sized chamfer).
    CHECK(volume(m) >= 2 * 2 * 1.3 - 1e-12);
    CHECK(volume(m) <= (2 + 2 * e) * (2 + 2 * e) * (1.3 + e) + 1e-12);
    int top = 0;
    for (int v = 0; v < m.V.rows(); ++v)
      if (std::abs(m.V(v, 2) - 0.3) < 1e-12 && m.V.row(v).head<2>().cwiseAbs().maxCoeff() < 1) {
        ++top;
        CHECK(V3(m.N.row(v)).dot(V3::UnitZ()) == doctest::Approx(1.0));  // -grad f
      }
    CHECK(top > 0);
    CHECK(normals_against_faces(m) == 0);
    CHECK(misclassified(g, m) == 0);
  }
  SUBCASE("a sphere around a grid corner") {
    const Grid<3> g = cube_grid(0, 1, 16, [](const V3& p) { return 0.6 - p.norm(); });
    const TriangleMesh m = marching_cubes(g);
    const Topology t = topology(m);
    CHECK(t.closed);
    CHECK(t.vertex_manifold);
    CHECK(t.euler == 2);
    CHECK(t.components == 1);
    CHECK(volume(m) > 0);
    CHECK(volume(m) < M_PI / 6 * 0.6 * 0.6 * 0.6 * (1 + 1e-5));  // an octant of the ball, less the chords
    CHECK(normals_against_faces(m) == 0);
    CHECK(misclassified(g, m) == 0);
  }
}

TEST_CASE("marching_cubes: all 256 sign patterns of one cube are closed, manifold, and separate the corners") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> mag(0.05, 1.0);
  for (int variant = 0; variant < 3; ++variant)
    for (int mask = 0; mask < 256; ++mask) {
      CAPTURE(variant);
      CAPTURE(mask);
      Grid<3> g;
      g.size = Eigen::Vector3i(2, 2, 2);
      g.store_all();
      for (int s = 0; s < 8; ++s) {
        const bool in = (mask >> s) & 1;
        const double m = variant == 0 ? 1.0 : mag(rng);
        g.set(s, variant == 2 ? (in ? 0.0 : -m) : (in ? m : -m));  // variant 2: inside exactly at iso
      }
      const TriangleMesh m = marching_cubes(g);
      if (mask == 0) {
        CHECK(m.F.rows() == 0);
        continue;
      }
      const Topology t = topology(m);
      CHECK(t.closed);
      CHECK(t.vertex_manifold);
      CHECK(t.all_used);
      CHECK(t.euler % 2 == 0);
      CHECK(volume(m) > 0);
      CHECK(unit_normals(m));
      CHECK(misclassified(g, m) == 0);
    }
}

TEST_CASE("marching_cubes: an ambiguous face is decided by the mean of its corners") {
  // Corners (0,0,0) and (1,1,0) inside: only the face z = 0 is ambiguous. Its mean decides
  // whether the two inside corners are joined (one component) or cut off apart (two).
  for (const auto& [in, out] : {std::pair<double, double>{1.0, 0.5}, {0.5, 1.0}, {1.0, 1.0}}) {
    CAPTURE(in);
    CAPTURE(out);
    Grid<3> g;
    g.size = Eigen::Vector3i(2, 2, 2);
    g.store_all(-out);
    g.set(0, in);
    g.set(3, in);
    const TriangleMesh m = marching_cubes(g);
    const Topology t = topology(m);
    CHECK(t.closed);
    CHECK(t.vertex_manifold);
    CHECK(t.components == (in >= out ? 1 : 2));
    CHECK(t.euler == 2 * t.components);
    CHECK(misclassified(g, m) == 0);
  }
}

TEST_CASE("marching_cubes: random fields (ambiguous faces between real cubes) stay closed and manifold") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 12; ++trial) {
    CAPTURE(trial);
    Grid<3> g;
    g.size = Eigen::Vector3i(3 + trial % 4, 2 + trial % 3, 4 + trial % 2);
    g.spacing = 0.5;
    g.store_all();
    for (std::int64_t s = 0; s < g.count(); ++s) g.set(s, trial % 3 == 0 ? std::round(u(rng)) : u(rng));  // with exact zeros
    const TriangleMesh m = marching_cubes(g);
    const Topology t = topology(m);
    CHECK(t.closed);
    CHECK(t.vertex_manifold);
    CHECK(t.all_used);
    CHECK(t.euler % 2 == 0);
    CHECK(misclassified(g, m) == 0);
  }
}

TEST_CASE("marching_cubes: a grid split into z-slabs is welded across the seams; bad grids are input errors") {
  // Over 32768 cubes: processed in several slabs when the machine has several cores. Slab
  // seams that were not welded would leave open edges; a race would make runs differ.
  const Grid<3> g = cube_grid(-1, 1, 40, [](const V3& p) { return 0.8 - p.norm() + 0.1 * std::sin(7 * p[0]); });
  const TriangleMesh a = marching_cubes(g), b = marching_cubes(g);
  CHECK(a.V == b.V);
  CHECK(a.F == b.F);
  for (int threads : {1, 3}) {   // as many slabs as threads asked for: the same mesh
    CAPTURE(threads);
    const TriangleMesh c = marching_cubes(g, 0.0, threads);
    CHECK(c.V == a.V);
    CHECK(c.F == a.F);
  }
  const Topology t = topology(a);
  CHECK(t.closed);
  CHECK(t.vertex_manifold);

  Grid<3> bad = g;
  bad.slot.pop_back();
  CHECK_THROWS_AS(marching_cubes(bad), InputError);
  bad.size = Eigen::Vector3i(0, 2, 2);
  CHECK_THROWS_AS(marching_cubes(bad), InputError);
}
