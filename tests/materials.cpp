// Several labels end to end: labelled sections of solids the tests build (a sphere in a shell,
// two spheres, three touching boxes; discs in 2D) -> reconstruct -> one closed shape per label.
#include <doctest/doctest.h>

#include <algorithm>
#include <map>
#include <set>

#include "analytic_sections.h"
#include "mesh_checks.h"
#include "xsr/eval/slice.h"
#include "xsr/io/mesh_io.h"
#include "xsr/reconstruct.h"
#include "xsr/sections/label_regions.h"
#include "xsr/sections/validate_sections.h"

using namespace xsr;
using namespace xsr::test;

namespace {

// The sections of several solids on the same planes, each solid's contours with its label.
Sections<3> labelled(const std::vector<std::pair<int, std::vector<Section<3>>>>& solids) {
  Sections<3> S;
  for (std::size_t k = 0; k < solids[0].second.size(); ++k) {
    Section<3> s = solids[0].second[k];
    s.contours.clear();
    for (const auto& [label, secs] : solids)
      for (const auto& c : secs[k].contours) {
        s.contours.push_back(c);
        s.labels.push_back(label);
      }
    S.sections.push_back(s);
  }
  return S;
}

std::vector<Section<3>> sphere_cuts(const Vec<3>& c, double r, const std::vector<std::pair<Vec<3>, Vec<3>>>& planes) {
  std::vector<Section<3>> out;
  for (const auto& [o, n] : planes) out.push_back(sphere_section(c, r, o, n, 96));
  return out;
}

using Tri = std::array<std::array<double, 3>, 3>;
// A mesh's triangles by their corners' coordinates, each rotated to start at its smallest corner.
std::set<Tri> triangles(const TriangleMesh& m, bool reversed) {
  std::set<Tri> out;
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
// How many triangles of a appear reversed in b: their shared interface.
template <class MA, class MB>
std::size_t shared(const MA& ma, const MB& mb) {
  const TriangleMesh a = mesh_of(ma), b = mesh_of(mb);
  const std::set<Tri> A = triangles(a, false), B = triangles(b, true);
  std::size_t n = 0;
  for (const Tri& t : A) n += B.count(t);
  return n;
}

struct Checked {
  std::vector<double> volume;   // per material
  double occupied = 0;          // the volume of their union's boundary mesh
};
Checked check_materials(const Result<3>& R, const std::vector<int>& labels) {
  Checked out;
  REQUIRE(R.materials.size() == labels.size());
  for (std::size_t l = 0; l < labels.size(); ++l) {
    CAPTURE(l);
    CHECK(R.materials[l].label == labels[l]);
    const TriangleMesh m = mesh_of(R.materials[l]);
    REQUIRE(m.F.rows() > 0);
    CHECK(closed_oriented_manifold(m));
    out.volume.push_back(mesh_volume(m));
  }
  const TriangleMesh all = mesh_of(R);
  CHECK(closed_oriented_manifold(all));
  out.occupied = mesh_volume(all);
  // No overlap and no gap: the materials fill exactly what their union's boundary holds.
  double sum = 0;
  for (double v : out.volume) sum += v;
  CHECK(sum == doctest::Approx(out.occupied).epsilon(1e-9));
  return out;
}

}  // namespace

TEST_CASE("materials: a sphere in a shell share the sphere's surface") {
  std::vector<std::pair<Vec<3>, Vec<3>>> planes;
  for (double z : {-0.7, -0.35, 0.0, 0.35, 0.7}) planes.push_back({Vec<3>(0, 0, z), Vec<3>::UnitZ()});
  planes.push_back({Vec<3>(0.1, 0, 0), Vec<3>(1, 0.2, 0.1)});
  planes.push_back({Vec<3>(0, -0.1, 0), Vec<3>(0.1, 1, -0.3)});
  const Sections<3> S = labelled({{1, sphere_cuts(Vec<3>::Zero(), 1.0, planes)}, {2, sphere_cuts(Vec<3>::Zero(), 0.5, planes)}});
  Options o;
  o.resolution = 40;
  const Result<3> R = reconstruct<3>(S, o);
  const Checked c = check_materials(R, {1, 2});
  const double shell = 4.0 / 3.0 * M_PI * (1.0 - 0.125), core = 4.0 / 3.0 * M_PI * 0.125;
  MESSAGE("shell " << c.volume[0] / shell << ", core " << c.volume[1] / core);
  CHECK(c.volume[0] / shell == doctest::Approx(1.0).epsilon(0.1));
  CHECK(c.volume[1] / core == doctest::Approx(1.0).epsilon(0.15));
  // The core's whole surface is the shell's inner surface, triangle for triangle.
  CHECK(shared(R.materials[1], R.materials[0]) == std::size_t(R.materials[1].F.rows()));
}

// Surface normals belong to one surface; with several materials they are left out, and the
// result says so: the same shapes as without them.
TEST_CASE("materials: surface normals are not used with several labels, with a warning") {
  std::vector<std::pair<Vec<3>, Vec<3>>> planes;
  for (double z : {-0.5, 0.0, 0.5}) planes.push_back({Vec<3>(0, 0, z), Vec<3>::UnitZ()});
  const Sections<3> S = labelled({{1, sphere_cuts(Vec<3>::Zero(), 1.0, planes)}, {2, sphere_cuts(Vec<3>::Zero(), 0.5, planes)}});
  Sections<3> N = S;
  for (Section<3>& sec : N.sections)
    for (const Points<3>& C : sec.contours) sec.surface_normals.push_back(C.rowwise().normalized());
  Options o;
  o.resolution = 24;
  o.gradient = Gradient::surface;
  const Result<3> a = reconstruct<3>(S, o), b = reconstruct<3>(N, o);
  CHECK(std::any_of(b.warnings.begin(), b.warnings.end(), [](const std::string& w) {
    return w == "the sections' surface normals are not used with several materials (labels)";
  }));
  REQUIRE(a.materials.size() == b.materials.size());
  for (std::size_t l = 0; l < a.materials.size(); ++l) CHECK(a.materials[l].V == b.materials[l].V);
}

TEST_CASE("materials: three touching boxes") {
  // Boxes [k, k+1] x [0, 1] x [0, 1], labels 1, 2, 3, cut by planes across all three and
  // through each alone.
  auto rect = [](double x0, double x1, double z) {
    Points<3> P(4, 3);
    P << x0, 0, z, x1, 0, z, x1, 1, z, x0, 1, z;
    return P;
  };
  Sections<3> S;
  for (double z : {0.2, 0.5, 0.8}) {
    Section<3> s;
    s.origin = Vec<3>(0, 0, z);
    s.normal = Vec<3>::UnitZ();
    for (int k = 0; k < 3; ++k) {
      s.contours.push_back(rect(k, k + 1, z));
      s.labels.push_back(k + 1);
    }
    S.sections.push_back(s);
  }
  for (double y : {0.3, 0.7}) {
    Section<3> s;
    s.origin = Vec<3>(0, y, 0);
    s.normal = Vec<3>::UnitY();
    for (int k = 0; k < 3; ++k) {
      Points<3> P(4, 3);
      P << k, y, 0, k, y, 1, k + 1, y, 1, k + 1, y, 0;
      s.contours.push_back(P);
      s.labels.push_back(k + 1);
    }
    S.sections.push_back(s);
  }
  Options o;
  o.resolution = 48;
  const Result<3> R = reconstruct<3>(S, o);
  const Checked c = check_materials(R, {1, 2, 3});
  for (std::size_t l = 0; l < 3; ++l) {
    MESSAGE("box " << l + 1 << ": volume " << c.volume[l]);
    CHECK(c.volume[l] == doctest::Approx(1.0).epsilon(0.2));
  }
  CHECK(shared(R.materials[0], R.materials[1]) > 0);
  CHECK(shared(R.materials[1], R.materials[2]) > 0);
  CHECK(shared(R.materials[0], R.materials[2]) == 0);
}

// The femur (libcgal-demo) cut by 200 parallel planes, each contour with a copy half its size
// about its centroid as label 2 (so that they overlap and nest). The polygon operations leave
// vertices of two regions' boundaries within the tolerance of each other (6 pairs here), one a
// rounding off the other's edge: neither was inserted into the other's edge, and on such data
// (the same contours written to JSON and read back) the face mesh refused a plane ("edges that
// cross each other"). Vertices of different boundaries within the tolerance are now one point.
TEST_CASE("materials: overlapping labelled contours whose boundaries leave vertices a hair apart") {
  const TriangleMesh femur = read_mesh(std::string(XSR_DATA_DIR) + "/meshes/femur.off");
  Box<3> box;
  for (Eigen::Index v = 0; v < femur.V.rows(); ++v) box.extend(Vec<3>(femur.V.row(v).transpose()));
  Sections<3> S = slice_mesh(femur, parallel_planes<3>(box, 200));
  for (Section<3>& s : S.sections) {
    const std::vector<Points<3>> given = s.contours;
    s.contours.clear();
    for (const Points<3>& C : given) {
      const Eigen::RowVector3d m = C.colwise().mean();
      s.contours.push_back(C);
      s.contours.push_back(((C.rowwise() - m) * 0.5).rowwise() + m);
      s.labels.push_back(1);
      s.labels.push_back(2);
    }
  }
  Options o;
  o.resolution = 48;
  o.warning = [](const std::string&) {};
  Sections<3> V = S;
  validate_sections<3>(V, "", o, o.warning);
  const double tol = o.plane_tolerance * default_domain(V).diagonal().norm();
  const LabelRegions<3> regions = label_regions<3>(V, "", tol, o.warning);
  int apart = 0;   // vertex pairs of two boundaries closer than tol but not the same point
  for (const Section<3>& b : regions.boundaries.sections)
    for (std::size_t i = 0; i < b.contours.size(); ++i)
      for (std::size_t j = i + 1; j < b.contours.size(); ++j)
        for (Eigen::Index p = 0; p < b.contours[i].rows(); ++p)
          for (Eigen::Index q = 0; q < b.contours[j].rows(); ++q) {
            const double d = (b.contours[i].row(p) - b.contours[j].row(q)).norm();
            apart += d > 0 && d <= tol;
          }
  CHECK(apart == 0);
  const Result<3> R = reconstruct<3>(S, o);
  check_materials(R, {1, 2});
}

TEST_CASE("materials: two spheres side by side stay apart") {
  std::vector<std::pair<Vec<3>, Vec<3>>> planes;
  for (double z : {-0.45, -0.15, 0.15, 0.45}) planes.push_back({Vec<3>(0, 0, z), Vec<3>::UnitZ()});
  planes.push_back({Vec<3>(0, 0.05, 0), Vec<3>(0.05, 1, 0.1)});
  planes.push_back({Vec<3>(-0.6, 0, 0), Vec<3>(1, 0, 0.2)});
  planes.push_back({Vec<3>(0.5, 0, 0), Vec<3>(1, 0.1, -0.1)});
  const Vec<3> a(-0.6, 0, 0), b(0.5, 0, 0);
  const Sections<3> S = labelled({{1, sphere_cuts(a, 0.6, planes)}, {2, sphere_cuts(b, 0.4, planes)}});
  Options o;
  o.resolution = 48;
  const Result<3> R = reconstruct<3>(S, o);
  const Checked c = check_materials(R, {1, 2});
  const double va = 4.0 / 3.0 * M_PI * 0.216, vb = 4.0 / 3.0 * M_PI * 0.064;
  MESSAGE("big " << c.volume[0] / va << ", small " << c.volume[1] / vb);
  CHECK(c.volume[0] / va == doctest::Approx(1.0).epsilon(0.1));
  CHECK(c.volume[1] / vb == doctest::Approx(1.0).epsilon(0.15));
  CHECK(shared(R.materials[0], R.materials[1]) == 0);
  for (const auto& m : R.materials) CHECK(euler_characteristic(mesh_of(m)) == 2);   // one sphere each
}

TEST_CASE("materials: 2D, a disc in a ring from touching intervals") {
  // Lines through the ring (r = 1, label 1) around the disc (r = 0.5, label 2): where a line
  // meets the disc its interval of the ring is split around the disc's, end to end.
  Sections<2> S;
  for (int i = 0; i < 7; ++i) {
    const double angle = M_PI * i / 7 + 0.1;
    const Vec<2> n(-std::sin(angle), std::cos(angle));
    const Vec<2> o = (0.12 * (i % 3) - 0.1) * n, dir(-n.y(), n.x());
    Section<2> s;
    s.origin = o;
    s.normal = n;
    const double d = n.dot(-o), outer = std::sqrt(1 - d * d);
    const Vec<2> foot = -d * n;   // the point of the line nearest the centre
    auto interval = [&](double t0, double t1, int label) {
      Points<2> P(2, 2);
      P.row(0) = (foot + t0 * dir).transpose();
      P.row(1) = (foot + t1 * dir).transpose();
      s.contours.push_back(P);
      s.labels.push_back(label);
    };
    if (std::abs(d) < 0.5) {
      const double inner = std::sqrt(0.25 - d * d);
      interval(-outer, -inner, 1);
      interval(-inner, inner, 2);
      interval(inner, outer, 1);
    } else {
      interval(-outer, outer, 1);
    }
    S.sections.push_back(s);
  }
  Options o;
  o.resolution = 128;
  const Result<2> R = reconstruct<2>(S, o);
  REQUIRE(R.materials.size() == 2);
  CHECK(R.materials[0].label == 1);
  CHECK(R.materials[1].label == 2);
  double sum = 0;
  for (const auto& m : R.materials) {
    CHECK(bg::is_valid(m.polygons));
    sum += bg::area(m.polygons);
  }
  CHECK(bg::is_valid(R.polygons));
  CHECK(sum == doctest::Approx(bg::area(R.polygons)).epsilon(1e-9));
  const double ring = bg::area(R.materials[0].polygons), disc = bg::area(R.materials[1].polygons);
  MESSAGE("ring " << ring / (0.75 * M_PI) << ", disc " << disc / (0.25 * M_PI));
  CHECK(ring / (0.75 * M_PI) == doctest::Approx(1.0).epsilon(0.1));
  CHECK(disc / (0.25 * M_PI) == doctest::Approx(1.0).epsilon(0.15));
  CHECK(R.materials[0].polygons.size() == 1);
  CHECK(R.materials[0].polygons[0].inners().size() == 1);   // the ring has the disc as its hole
}

TEST_CASE("materials: circles of two labels that overlap or touch at a point") {
  // One plane, circles r 0.6 at x = 0 (label 1) and r 0.4 at x = d (label 2): at d = 0.95 they
  // overlap (the overlap goes to the smaller, with a warning), at d = 1 they touch at a point.
  auto circle = [](double cx, double r) {
    Points<3> P(64, 3);
    for (int i = 0; i < 64; ++i) P.row(i) << cx + r * std::cos(2 * M_PI * i / 64), r * std::sin(2 * M_PI * i / 64), 0;
    return P;
  };
  for (double d : {0.95, 1.0}) {
    CAPTURE(d);
    Sections<3> S;
    Section<3> s;
    s.normal = Vec<3>::UnitZ();
    s.contours = {circle(0, 0.6), circle(d, 0.4)};
    s.labels = {1, 2};
    S.sections.push_back(s);
    Options o;
    o.resolution = 32;
    const Result<3> R = reconstruct<3>(S, o);
    check_materials(R, {1, 2});
    CHECK(count_containing(R.warnings, "overlap") == (d < 1 ? 1 : 0));
  }
}
