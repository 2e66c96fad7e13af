// Several labels (materials) reconstructed together from labelled sections of solids this
// program builds itself: a sphere in a shell, two spheres 0.1 apart, two spheres touching at a
// point, two spheres overlapping slightly, three touching boxes, and a mesh of Debian's
// libcgal-demo with a core of label 2 (the same mesh scaled by 0.3 about its centroid: the
// bunny's copy at 0.5 or 0.4 crosses its surface, at 0.3 it lies inside). Each is cut by a
// parallel stack of 8 planes and by 10 spread planes (spread_planes, seed 1). Per label: V̂ and
// Â against the exact volume and area of that label's solid, d̂_H against a reference mesh of it
// (docs/metrics.md), and whether its mesh is closed and oriented. Per run: the triangles each
// pair of labels shares (the same three corners, reversed), whether the triangles no two labels
// share are exactly the boundary of the occupied region (the Result's own V, F), the relative
// gap |Σ label volumes − occupied volume| / occupied volume, the warnings and the seconds.
//
//   materials_3d MESH_DIR OUT_DIR [RESOLUTION [MESH]]
//
// MESH (default bunny00) is read from MESH_DIR/MESH.off; without it that case is skipped.
// Writes OUT_DIR/materials_<N>_<cut>_<label>.off (N the case's number from 1, in the order of
// the table; _all.off the occupied region) and OUT_DIR/materials_3d.md.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/io/mesh_io.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {

// ---- meshes and their measures ----------------------------------------------------------------

double mesh_volume(const TriangleMesh& m) {   // divergence theorem, positive when outward
  double v = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    v += Vec<3>(m.V.row(m.F(f, 0))).dot(Vec<3>(m.V.row(m.F(f, 1))).cross(Vec<3>(m.V.row(m.F(f, 2))))) / 6.0;
  return v;
}

double mesh_area(const TriangleMesh& m) {
  double a = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Vec<3> p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), r = m.V.row(m.F(f, 2));
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

// Closed and consistently oriented: every directed edge once, and its reverse once.
bool closed_oriented(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> e;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int j = 0; j < 3; ++j) e[{m.F(f, j), m.F(f, (j + 1) % 3)}]++;
  for (const auto& [k, n] : e)
    if (n != 1 || !e.count({k.second, k.first})) return false;
  return m.F.rows() > 0;
}

TriangleMesh join(const TriangleMesh& a, const TriangleMesh& b, bool invert_b) {
  TriangleMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.V << a.V, b.V;
  m.F.topRows(a.F.rows()) = a.F;
  for (Eigen::Index f = 0; f < b.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) m.F(a.F.rows() + f, k) = int(a.V.rows()) + b.F(f, invert_b ? 2 - k : k);
  return m;
}

// The surface of revolution of a profile (x, ρ) about the x axis, n segments around it; the
// profile starts and ends on the axis (ρ = 0). Oriented outward.
TriangleMesh revolve(const std::vector<std::array<double, 2>>& profile, int n) {
  const int m = int(profile.size()) - 2;   // rings
  TriangleMesh t;
  t.V.resize(2 + m * n, 3);
  t.V.row(0) << profile.front()[0], 0, 0;
  t.V.row(1) << profile.back()[0], 0, 0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) {
      const double phi = 2 * M_PI * j / n, rho = profile[std::size_t(i + 1)][1];
      t.V.row(2 + i * n + j) << profile[std::size_t(i + 1)][0], rho * std::cos(phi), rho * std::sin(phi);
    }
  std::vector<std::array<int, 3>> F;
  auto ring = [&](int i, int j) { return 2 + i * n + (j % n); };
  for (int j = 0; j < n; ++j) {
    F.push_back({0, ring(0, j + 1), ring(0, j)});
    F.push_back({1, ring(m - 1, j), ring(m - 1, j + 1)});
    for (int i = 0; i + 1 < m; ++i) {
      F.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      F.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  t.F.resize(Eigen::Index(F.size()), 3);
  for (std::size_t f = 0; f < F.size(); ++f) t.F.row(Eigen::Index(f)) << F[f][0], F[f][1], F[f][2];
  if (mesh_volume(t) < 0) t.F.col(1).swap(t.F.col(2));
  return t;
}

// The sphere of centre (cx, 0, 0) and radius r as a surface of revolution.
TriangleMesh sphere_mesh(double cx, double r, int n = 256) {
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i <= n / 2; ++i) {
    const double t = M_PI * (1.0 - double(i) / (n / 2));
    p.push_back({cx + r * std::cos(t), i == 0 || i == n / 2 ? 0.0 : r * std::sin(t)});
  }
  return revolve(p, n);
}

// The box [lo, hi] as 12 outward triangles.
TriangleMesh box_mesh(const Vec<3>& lo, const Vec<3>& hi) {
  TriangleMesh t;
  t.V.resize(8, 3);
  for (int c = 0; c < 8; ++c)
    t.V.row(c) << (c & 1 ? hi : lo).x(), (c & 2 ? hi : lo).y(), (c & 4 ? hi : lo).z();
  t.F.resize(12, 3);
  t.F << 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5;
  return t;
}

// ---- sections of analytic solids --------------------------------------------------------------

// A frame (u, v) of the plane with unit normal n, u × v = n.
std::pair<Vec<3>, Vec<3>> frame(const Vec<3>& n) {
  const int a = std::abs(n.x()) < 0.6 ? 0 : 1;
  const Vec<3> u = n.cross(Vec<3>::Unit(a)).normalized();
  return {u, n.cross(u)};
}

// The circle where the plane (o, n) cuts the sphere (c, r), m points counter-clockwise seen
// from the normal's side; empty when the plane misses it.
std::vector<Points<3>> sphere_contours(const Vec<3>& c, double r, const Vec<3>& o, const Vec<3>& n, int m = 128) {
  const double d = n.dot(c - o);
  if (std::abs(d) >= r) return {};
  const Vec<3> centre = c - d * n;
  const double rho = std::sqrt(r * r - d * d);
  const auto [u, v] = frame(n);
  Points<3> P(m, 3);
  for (int i = 0; i < m; ++i) {
    const double t = 2 * M_PI * i / m;
    P.row(i) = (centre + rho * (std::cos(t) * u + std::sin(t) * v)).transpose();
  }
  return {P};
}

// The convex polygon where the plane (o, n) cuts the box [lo, hi]: the crossings of its 12
// edges, each computed from the edge's lower corner to its upper one (so that two boxes sharing
// an edge get the same point), counter-clockwise seen from the normal's side.
std::vector<Points<3>> box_contours(const Vec<3>& lo, const Vec<3>& hi, const Vec<3>& o, const Vec<3>& n) {
  auto corner = [&](int c) { return Vec<3>((c & 1 ? hi : lo).x(), (c & 2 ? hi : lo).y(), (c & 4 ? hi : lo).z()); };
  std::vector<Vec<3>> pts;
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (a & bit) continue;
      const Vec<3> p = corner(a), q = corner(a | bit);
      const double sp = n.dot(p - o), sq = n.dot(q - o);
      if ((sp < 0) == (sq < 0)) continue;
      const Vec<3> x = p + (sp / (sp - sq)) * (q - p);
      bool seen = false;
      for (const Vec<3>& y : pts) seen = seen || (x - y).norm() < 1e-12;
      if (!seen) pts.push_back(x);
    }
  if (pts.size() < 3) return {};
  Vec<3> centre = Vec<3>::Zero();
  for (const Vec<3>& p : pts) centre += p / double(pts.size());
  const auto [u, v] = frame(n);
  std::sort(pts.begin(), pts.end(), [&, u = u, v = v](const Vec<3>& p, const Vec<3>& q) {
    return std::atan2((p - centre).dot(v), (p - centre).dot(u)) < std::atan2((q - centre).dot(v), (q - centre).dot(u));
  });
  Points<3> P(Eigen::Index(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) P.row(Eigen::Index(i)) = pts[i].transpose();
  return {P};
}

// ---- the cases --------------------------------------------------------------------------------

// One labelled solid: its contours on a plane, its reference mesh (for d̂_H) and its exact
// volume and area.
struct Solid {
  int label;
  std::string name;
  std::function<std::vector<Points<3>>(const Vec<3>& o, const Vec<3>& n)> contours;
  TriangleMesh reference;
  double volume, area;
};

struct Case {
  std::string name;
  std::vector<Solid> solids;
  Box<3> box;            // around every solid
  int stack_axis;        // the parallel stack's planes are perpendicular to it
  bool enclosed = false; // the second solid lies inside the first
  bool apart = false;    // the solids do not touch
  bool point = false;    // the solids touch at one point
};

// Every solid's contours on every plane, with their labels.
Sections<3> labelled_sections(const Case& c, const std::vector<Section<3>>& planes) {
  Sections<3> S;
  for (const Section<3>& p : planes) {
    Section<3> s;
    s.origin = p.origin;
    s.normal = p.normal.normalized();
    for (const Solid& solid : c.solids)
      for (const Points<3>& P : solid.contours(s.origin, s.normal)) {
        s.contours.push_back(P);
        s.labels.push_back(solid.label);
      }
    S.sections.push_back(s);
  }
  return S;
}

// k planes perpendicular to the axis, evenly spaced inside the box.
std::vector<Section<3>> parallel_stack(const Box<3>& box, int axis, int k) {
  std::vector<Section<3>> planes(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    planes[std::size_t(i)].normal = Vec<3>::Unit(axis);
    planes[std::size_t(i)].origin = box.center();
    planes[std::size_t(i)].origin[axis] = box.min()[axis] + (i + 0.5) * box.sizes()[axis] / k;
  }
  return planes;
}

double ball_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }
double sphere_area(double r) { return 4.0 * M_PI * r * r; }

Solid sphere_solid(int label, const std::string& name, double cx, double r) {
  const Vec<3> c(cx, 0, 0);
  return {label, name, [c, r](const Vec<3>& o, const Vec<3>& n) { return sphere_contours(c, r, o, n); },
          sphere_mesh(cx, r), ball_volume(r), sphere_area(r)};
}

// Two balls (0, R) and (d, r) that overlap; the second keeps the overlap: the first is the ball
// minus the second (a surface of revolution, its exact volume and area from the caps).
Solid dented_sphere(int label, const std::string& name, double R, double d, double r) {
  const double a = (d * d + R * R - r * r) / (2 * d);   // the plane of the circle where they meet
  const double h1 = R - a, h2 = r - (d - a);           // cap heights: the first's beyond a, the second's before
  auto cap_volume = [](double rho, double h) { return M_PI * h * h * (3 * rho - h) / 3; };
  const double volume = ball_volume(R) - cap_volume(R, h1) - cap_volume(r, h2);
  const double area = sphere_area(R) - 2 * M_PI * R * h1 + 2 * M_PI * r * h2;
  const int n = 256;
  std::vector<std::array<double, 2>> p;
  const double t1 = std::acos(a / R), f1 = std::acos((a - d) / r);
  for (int i = 0; i <= n / 2; ++i) {   // the first sphere from x = -R to the circle
    const double t = M_PI - (M_PI - t1) * i / (n / 2);
    p.push_back({R * std::cos(t), i == 0 ? 0.0 : R * std::sin(t)});
  }
  for (int i = 1; i <= n / 4; ++i) {   // the second, inside the first, back to the axis
    const double f = f1 + (M_PI - f1) * i / (n / 4);
    p.push_back({d + r * std::cos(f), i == n / 4 ? 0.0 : r * std::sin(f)});
  }
  return {label, name, [R](const Vec<3>& o, const Vec<3>& nn) { return sphere_contours(Vec<3>::Zero(), R, o, nn); },
          revolve(p, n), volume, area};
}

Solid box_solid(int label, const std::string& name, const Vec<3>& lo, const Vec<3>& hi) {
  const Vec<3> s = hi - lo;
  return {label, name, [lo, hi](const Vec<3>& o, const Vec<3>& n) { return box_contours(lo, hi, o, n); },
          box_mesh(lo, hi), s.prod(), 2 * (s.x() * s.y() + s.y() * s.z() + s.z() * s.x())};
}

Box<3> box_of(const std::vector<Solid>& solids) {
  Box<3> b;
  for (const Solid& s : solids)
    for (Eigen::Index i = 0; i < s.reference.V.rows(); ++i) b.extend(s.reference.V.row(i).transpose());
  return b;
}

// The mesh of MESH_DIR and its copy scaled by `scale` about its centroid, label 1 around label 2.
// Their contours come from slice_mesh, one plane at a time.
Case mesh_with_core(const std::string& name, const TriangleMesh& outer, double scale) {
  Vec<3> centroid = Vec<3>::Zero();   // of the solid: Σ over faces of the tetrahedra to the origin
  double volume = 0;
  for (Eigen::Index f = 0; f < outer.F.rows(); ++f) {
    const Vec<3> p = outer.V.row(outer.F(f, 0)), q = outer.V.row(outer.F(f, 1)), r = outer.V.row(outer.F(f, 2));
    const double v = p.dot(q.cross(r)) / 6.0;
    volume += v;
    centroid += v * (p + q + r) / 4.0;
  }
  centroid /= volume;
  TriangleMesh core = outer;
  for (Eigen::Index i = 0; i < core.V.rows(); ++i)
    core.V.row(i) = (centroid + scale * (Vec<3>(outer.V.row(i)) - centroid)).transpose();
  auto slicer = [](const TriangleMesh& m) {
    return [m](const Vec<3>& o, const Vec<3>& n) {
      Section<3> p;
      p.origin = o;
      p.normal = n;
      return slice_mesh(m, {p}).sections[0].contours;
    };
  };
  Case c;
  c.name = name + " with core";
  c.enclosed = true;
  c.solids.push_back({1, name, slicer(outer), join(outer, core, true), mesh_volume(outer) - mesh_volume(core),
                      mesh_area(outer) + mesh_area(core)});
  c.solids.push_back({2, name + " × " + std::to_string(scale).substr(0, 3), slicer(core), core, mesh_volume(core), mesh_area(core)});
  c.box = box_of({c.solids[0]});
  c.box.sizes().maxCoeff(&c.stack_axis);
  return c;
}

// How far the core's contours stay inside the outer ones: the number of core contour points
// outside the outer contours' even-odd fill, over all planes (0 when the core is inside).
int core_points_outside(const Sections<3>& S) {
  int outside = 0;
  for (const Section<3>& s : S.sections) {
    const auto [u, v] = frame(s.normal);
    auto inside = [&](const Vec<3>& x) {
      bool in = false;
      for (std::size_t c = 0; c < s.contours.size(); ++c) {
        if (s.label(c) != 1) continue;
        const Points<3>& P = s.contours[c];
        for (Eigen::Index i = 0, j = P.rows() - 1; i < P.rows(); j = i++) {
          const double xi = (Vec<3>(P.row(i)) - s.origin).dot(u), yi = (Vec<3>(P.row(i)) - s.origin).dot(v);
          const double xj = (Vec<3>(P.row(j)) - s.origin).dot(u), yj = (Vec<3>(P.row(j)) - s.origin).dot(v);
          const double px = (x - s.origin).dot(u), py = (x - s.origin).dot(v);
          if ((yi > py) != (yj > py) && px < xi + (py - yi) * (xj - xi) / (yj - yi)) in = !in;
        }
      }
      return in;
    };
    for (std::size_t c = 0; c < s.contours.size(); ++c)
      if (s.label(c) == 2)
        for (Eigen::Index i = 0; i < s.contours[c].rows(); ++i) outside += !inside(s.contours[c].row(i).transpose());
  }
  return outside;
}

// ---- interfaces -------------------------------------------------------------------------------

using Tri = std::array<std::array<double, 3>, 3>;
// A mesh's triangles by their corners' coordinates, each rotated to start at its smallest corner.
std::multiset<Tri> triangles(const TriangleMesh& m, bool reversed) {
  std::multiset<Tri> out;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    Tri t;
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(f, reversed ? 2 - k : k);
      t[std::size_t(k)] = {m.V(v, 0), m.V(v, 1), m.V(v, 2)};
    }
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.insert(t);
  }
  return out;
}

template <class M>
TriangleMesh mesh_of(const M& r) {
  TriangleMesh m;
  m.V = r.V;
  m.F = r.F;
  return m;
}

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}
std::string sci(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1e", x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: materials_3d MESH_DIR OUT_DIR [RESOLUTION [MESH]]\n";
    return 2;
  }
  const std::string dir = argv[1], out = argv[2];
  const int resolution = argc > 3 ? std::atoi(argv[3]) : 96;
  const std::string mesh_name = argc > 4 ? argv[4] : "bunny00";

  std::vector<Case> cases;
  {
    Case c{"sphere in a shell", {}, {}, 2};
    const Solid ball = sphere_solid(1, "", 0, 1.0), core = sphere_solid(2, "core r 0.5", 0, 0.5);
    Solid shell = ball;
    shell.name = "shell r 0.5–1";
    shell.reference = join(ball.reference, core.reference, true);
    shell.volume = ball.volume - core.volume;
    shell.area = ball.area + core.area;
    c.solids = {shell, core};
    c.box = box_of(c.solids);
    c.enclosed = true;
    cases.push_back(c);
  }
  {
    Case c{"two spheres 0.1 apart", {sphere_solid(1, "r 0.6", 0, 0.6), sphere_solid(2, "r 0.4", 1.1, 0.4)}, {}, 2};
    c.box = box_of(c.solids);
    c.apart = true;
    cases.push_back(c);
  }
  {
    // Centres 1.0 apart: the spheres touch at one point.
    Case c{"two spheres touching", {sphere_solid(1, "r 0.6", 0, 0.6), sphere_solid(2, "r 0.4", 1.0, 0.4)}, {}, 2};
    c.box = box_of(c.solids);
    c.point = true;
    cases.push_back(c);
  }
  {
    // Centres 0.95 apart: the balls overlap by 0.05 along the line of centres.
    Case c{"two spheres overlapping 0.05",
           {dented_sphere(1, "r 0.6 minus the r 0.4 ball", 0.6, 0.95, 0.4), sphere_solid(2, "r 0.4", 0.95, 0.4)},
           {},
           2};
    c.box = box_of(c.solids);
    cases.push_back(c);
  }
  {
    Case c{"three touching boxes", {}, {}, 2};
    for (int k = 0; k < 3; ++k)
      c.solids.push_back(box_solid(k + 1, "[" + std::to_string(k) + "," + std::to_string(k + 1) + "]×[0,1]²",
                                   Vec<3>(k, 0, 0), Vec<3>(k + 1, 1, 1)));
    c.box = box_of(c.solids);
    cases.push_back(c);
  }
  {
    std::ifstream probe(dir + "/" + mesh_name + ".off");
    if (probe) cases.push_back(mesh_with_core(mesh_name, read_mesh(dir + "/" + mesh_name + ".off"), 0.3));
    else std::cerr << "materials_3d: no " << dir << "/" << mesh_name << ".off, skipping that case\n";
  }

  std::ostringstream labels_table, runs_table;
  labels_table << "| case | cut | label | solid | V̂ | Â | d̂_H | closed, oriented | triangles |\n"
                  "|---|---|---:|---|---:|---:|---:|---|---:|\n";
  runs_table << "| case | cut | shared triangles per pair of labels | unshared = occupied boundary | relative gap | "
                "warnings (overlap) | seconds |\n"
                "|---|---|---|---|---:|---|---:|\n";
  // What the summary above the tables says.
  int runs = 0, done = 0, open_meshes = 0, bad_boundary = 0;
  double worst_gap = 0, worst_hausdorff = 0;
  std::string worst_hausdorff_at, failures, enclosed, apart, point;
  const auto t_start = std::chrono::steady_clock::now();
  for (const Case& c : cases) {
    const std::pair<std::string, std::vector<Section<3>>> cuts[] = {
        {"parallel8", parallel_stack(c.box, c.stack_axis, 8)}, {"spread10", spread_planes<3>(c.box, 10, 1)}};
    for (const auto& [cut, planes] : cuts) {
      ++runs;
      const Sections<3> S = labelled_sections(c, planes);
      if (c.enclosed)
        if (const int n = core_points_outside(S))
          std::cerr << c.name << ", " << cut << ": " << n << " core contour points outside the outer contours\n";
      Options o;
      o.resolution = resolution;
      std::vector<std::string> warnings;
      o.warning = [&](const std::string& w) { warnings.push_back(w); };
      Result<3> R;
      try {
        R = reconstruct<3>(S, o);
      } catch (const std::exception& e) {   // reported in the table, the other runs go on
        std::cout << c.name << ", " << cut << ": reconstruct failed: " << e.what() << "\n" << std::flush;
        runs_table << "| " << c.name << " | " << cut << " | **reconstruct failed**: " << e.what() << " | | | "
                   << warnings.size() << " | |\n";
        for (const Solid& solid : c.solids)
          labels_table << "| " << c.name << " | " << cut << " | " << solid.label << " | " << solid.name
                       << " | | | | **failed** | |\n";
        failures += std::string(failures.empty() ? "" : "; ") + c.name + ", " + cut + " (" + e.what() + ")";
        continue;
      }
      ++done;
      const std::string stem = out + "/materials_" + std::to_string(&c - cases.data() + 1) + "_" + cut;
      write_mesh(stem + "_all.off", R.V, R.F, R.N);

      std::vector<TriangleMesh> meshes;
      double sum = 0;
      for (const Solid& solid : c.solids) {
        const auto it = std::find_if(R.materials.begin(), R.materials.end(),
                                     [&](const Material<3>& m) { return m.label == solid.label; });
        TriangleMesh m;
        if (it != R.materials.end()) m = mesh_of(*it);
        meshes.push_back(m);
        write_mesh(stem + "_" + std::to_string(solid.label) + ".off", m.V, m.F);
        const bool closed = closed_oriented(m);
        open_meshes += !closed;
        const double v = mesh_volume(m);
        sum += v;
        double hausdorff = std::nan("");
        try {
          hausdorff = metrics_3(solid.reference, m, [](const std::string&) {}).hausdorff;
        } catch (const std::exception& e) {
          std::cerr << c.name << ", " << cut << ", label " << solid.label << ": no d̂_H: " << e.what() << "\n";
        }
        if (hausdorff > worst_hausdorff) {
          worst_hausdorff = hausdorff;
          worst_hausdorff_at = c.name + ", " + cut + ", label " + std::to_string(solid.label);
        }
        labels_table << "| " << c.name << " | " << cut << " | " << solid.label << " | " << solid.name << " | "
                     << fixed(v / solid.volume, 4) << " | " << fixed(mesh_area(m) / solid.area, 4) << " | "
                     << fixed(hausdorff, 4) << " | " << (closed ? "yes" : "**no**") << " | " << m.F.rows() << " |\n";
      }
      // Interfaces: the triangles of a that appear reversed in b.
      std::string pairs;
      std::vector<std::multiset<Tri>> fwd, rev;
      for (const TriangleMesh& m : meshes) {
        fwd.push_back(triangles(m, false));
        rev.push_back(triangles(m, true));
      }
      std::vector<std::multiset<Tri>> left = fwd;   // each label's triangles no other label has reversed
      for (std::size_t a = 0; a < meshes.size(); ++a)
        for (std::size_t b = a + 1; b < meshes.size(); ++b) {
          std::size_t n = 0;
          for (const Tri& t : fwd[a])
            if (rev[b].count(t)) {
              ++n;
              left[a].erase(left[a].find(t));
            }
          for (const Tri& t : fwd[b])
            if (rev[a].count(t)) left[b].erase(left[b].find(t));
          pairs += (pairs.empty() ? "" : ", ") + std::to_string(c.solids[a].label) + "–" +
                   std::to_string(c.solids[b].label) + ": " + std::to_string(n);
          if (c.enclosed && b == 1)
            enclosed += std::string(enclosed.empty() ? "" : ", ") + c.name + " " + cut + " " + std::to_string(n) +
                        " of " + std::to_string(meshes[1].F.rows());
          if (c.apart && n > 0) apart += std::string(apart.empty() ? "" : ", ") + cut + ": " + std::to_string(n);
          if (c.point) point += std::string(point.empty() ? "" : ", ") + cut + ": " + std::to_string(n);
        }
      std::multiset<Tri> unshared;
      for (const auto& l : left) unshared.insert(l.begin(), l.end());
      const TriangleMesh all = mesh_of(R);
      const bool boundary = unshared == triangles(all, false) && closed_oriented(all);
      bad_boundary += !boundary;
      const double occupied = mesh_volume(all), gap = std::abs(sum - occupied) / occupied;
      worst_gap = std::max(worst_gap, gap);
      int overlaps = 0;
      for (const std::string& w : warnings) overlaps += w.find("overlap") != std::string::npos;
      runs_table << "| " << c.name << " | " << cut << " | " << pairs << " | " << (boundary ? "yes" : "**no**") << " | "
                 << sci(gap) << " | " << warnings.size() << " (" << overlaps << ") | " << fixed(R.timings.total, 1)
                 << " |\n";
      std::cout << c.name << ", " << cut << ": " << R.materials.size() << " labels, " << pairs << ", gap " << sci(gap)
                << ", " << warnings.size() << " warnings, " << fixed(R.timings.total, 1) << " s\n"
                << std::flush;
      for (const std::string& w : warnings) std::cout << "  warning: " << w << "\n";
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  std::ofstream md(out + "/materials_3d.md");
  md << "# Several labels (materials) reconstructed together\n\n"
        "Produced by `examples3d/materials_3d.cpp` (`make experiments` runs it at `RES3`); this run: resolution "
     << resolution << ", " << fixed(seconds, 0)
     << " s for the whole program (reconstructions and measures) on the machine that ran it.\n\n"
        "Labelled sections of solids the program builds itself: a ball r 1 (label 1) around a core r 0.5 "
        "(label 2); two balls r 0.6 and r 0.4 (labels 1, 2) 0.1 apart, touching at one point, and overlapping "
        "by 0.05 along the line of their centres; three unit boxes [k, k+1]×[0,1]² side by side (labels 1, 2, 3); "
        "and `"
     << mesh_name
     << ".off` of Debian's libcgal-demo (label 1) around a copy of it scaled by 0.3 about its centroid "
        "(label 2; at 0.5 or 0.4 the copy crosses the surface). The spheres' contours are exact circles (128 "
        "points), the boxes' exact polygons (each crossing computed once per box edge, so touching boxes get the "
        "same points), the mesh's and its core's by `slice_mesh`. Cuts: `parallel8`, 8 planes perpendicular to z "
        "(for the analytic solids, so that every plane crosses the labels side by side) or to the mesh's longest "
        "axis, evenly spaced over the solids' box; `spread10`, `spread_planes` with 10 planes and seed 1 (8 "
        "across the longest axis, tilted up to 25°, two along it).\n\n"
        "Per label: V̂ and Â against the exact volume and area of that label's solid (the shell: the ball less "
        "the core, both spheres' areas; overlapping spheres: the larger less the smaller ball, the smaller "
        "whole; the mesh: its own, less or plus its core's), d̂_H by `metrics_3` against a reference mesh of it "
        "over the diagonal of that reference's box (docs/metrics.md; spheres as surfaces of revolution of "
        "65 024 triangles, the shell as its outer sphere with the inner one inverted); closed, oriented: every "
        "directed edge of the label's mesh once and its reverse once. Per run: the triangles each pair of "
        "labels shares (the same three corner positions, in reverse order); whether the triangles no two "
        "labels share are exactly those of the Result's own mesh (the boundary of the occupied region) and that "
        "mesh is closed; the relative gap |Σ label volumes − occupied volume| / occupied volume (0 up to "
        "rounding when the labels neither overlap nor leave holes); the warnings of the run (of them, those "
        "about overlapping contours); the seconds of the reconstruction (`Timings::total`).\n\n"
        "What the numbers show:\n\n"
     << "- " << done << " of " << runs << " runs reconstructed; "
     << (open_meshes == 0 ? "every label's mesh is closed and oriented"
                          : std::to_string(open_meshes) + " label meshes are not closed and oriented")
     << "; "
     << (bad_boundary == 0 ? "in every run the triangles no two labels share are the occupied region's boundary"
                           : "in " + std::to_string(bad_boundary) +
                                 " runs the unshared triangles are not the occupied region's boundary")
     << "; the largest relative gap is " << sci(worst_gap) << ".\n";
  if (!enclosed.empty())
    md << "- An enclosed label's surface is entirely interface: triangles of the core found reversed in the label "
          "around it: "
       << enclosed << ".\n";
  if (!apart.empty())
    md << "- The two spheres 0.1 apart come out touching (shared triangles " << apart
       << "): between the planes nothing says that the gap is there, and each label's shape swells into it "
          "as it does between the planes elsewhere (V̂ above 1).\n";
  if (!point.empty())
    md << "- The two spheres touching at one point come out sharing a patch of their surfaces (shared "
          "triangles "
       << point << "), for the same reason.\n";
  if (worst_hausdorff > 0)
    md << "- Where few planes cut a label (the mesh's small core, the boxes' ends under the spread planes), its "
          "shape between them is the method's guess, as for a single label: the largest d̂_H, "
       << fixed(worst_hausdorff, 4) << ", is at " << worst_hausdorff_at << ".\n";
  if (!failures.empty())
    md << "- Failed: " << failures
       << ". Contours of different labels that cross in a plane reach the face meshes (the constrained "
          "triangulation of each cell face) as they are, and their crossing stops the reconstruction there, "
          "before the overlap would go to the smaller contour with a warning.\n";
  md << "\nPer label:\n\n" << labels_table.str() << "\nPer run (resolution " << resolution << "):\n\n" << runs_table.str();
  return 0;
}
