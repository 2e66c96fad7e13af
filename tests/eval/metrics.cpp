#include "xsr/eval/metrics.h"

#include <doctest/doctest.h>

#include "test_meshes.h"

#include <CGAL/Random.h>

#include <array>
#include <cmath>
#include <map>

#include "xsr/eval/shapes_2.h"
#include "xsr/eval/slice.h"
#include "xsr/io/mesh_io.h"
#include "xsr/reconstruct.h"

namespace {
using xsr::test::icosphere;
using xsr::test::max_edge;


// A regular n-gon approximating the disc of radius r centred at (cx, cy).
xsr::MultiPolygon2 disc(double r, double cx = 0, double cy = 0, int n = 4096) {
  xsr::Polygon2 p;
  for (int i = 0; i < n; ++i)
    xsr::bg::append(p.outer(), xsr::Point2(cx + r * std::cos(2 * M_PI * i / n), cy + r * std::sin(2 * M_PI * i / n)));
  xsr::bg::append(p.outer(), p.outer().front());
  return {p};
}

xsr::Section<2> line(Eigen::Vector2d o, Eigen::Vector2d n) {
  xsr::Section<2> s;
  s.origin = o;
  s.normal = n.normalized();
  return s;
}

xsr::TriangleMesh scaled(xsr::TriangleMesh m, double k, Eigen::RowVector3d shift = Eigen::RowVector3d::Zero()) {
  m.V = (m.V * k).rowwise() + shift;
  return m;
}

double diagonal(const xsr::TriangleMesh& m) { return (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm(); }

}  // namespace

TEST_CASE("metrics_2: identical shapes give 0 and 0") {
  const auto f = xsr::flower_shape();
  const auto m = xsr::metrics_2(f, f);
  CHECK(m.sym_diff < 1e-9);
  CHECK(m.hausdorff < 1e-12);
  CHECK(std::isnan(m.section_error));
}

TEST_CASE("metrics_2: a shifted disc gives the lens area and the shift as Hausdorff distance") {
  const double r = 1, d = 0.2;
  const auto m = xsr::metrics_2(disc(r), disc(r, d, 0));
  // Two discs at distance d overlap in a lens of area 2r² acos(d/2r) − (d/2)·sqrt(4r² − d²).
  const double lens = 2 * r * r * std::acos(d / (2 * r)) - d / 2 * std::sqrt(4 * r * r - d * d);
  CHECK(m.sym_diff == doctest::Approx(2 * (M_PI * r * r - lens) / (M_PI * r * r)).epsilon(1e-4));
  CHECK(m.hausdorff == doctest::Approx(d / (2 * std::sqrt(2.0) * r)).epsilon(2e-3));  // diagonal 2√2 r

  const auto big = xsr::metrics_2(disc(r), disc(1.1 * r));
  CHECK(big.sym_diff == doctest::Approx(0.21).epsilon(1e-4));
  CHECK(big.hausdorff == doctest::Approx(0.1 * r / (2 * std::sqrt(2.0) * r)).epsilon(2e-3));

  const auto none = xsr::metrics_2(disc(r), xsr::MultiPolygon2{});
  CHECK(none.sym_diff == doctest::Approx(1.0));
  CHECK(std::isinf(none.hausdorff));
}

// A reconstruction that holds its intervals passes through points of the reference's boundary
// (the interval ends): the symmetric difference must still obey the triangle inequality against
// the marching-squares reconstruction, which is within a hair of it. (Boost.Geometry's overlay
// returned 0.119 for 0.186 on this pair.)
TEST_CASE("metrics_2: a reconstruction through the reference's boundary points") {
  using namespace xsr;
  const MultiPolygon2 flower = flower_shape(6);
  std::vector<Section<2>> lines;
  for (int k = 0; k < 8; ++k) {
    Section<2> l;
    l.origin = Vec<2>::Zero();
    l.normal = Vec<2>(-std::sin(M_PI * k / 8), std::cos(M_PI * k / 8));
    lines.push_back(l);
  }
  const Sections<2> S = slice_polygon(flower, lines);
  Options o;
  o.resolution = 128;
  const Result<2> held = reconstruct<2>(S, o);
  o.extraction = Extraction::grid;
  const Result<2> grid = reconstruct<2>(S, o);
  const double a = metrics_2(flower, held.polygons).sym_diff, b = metrics_2(flower, grid.polygons).sym_diff;
  const double between = metrics_2(grid.polygons, held.polygons).sym_diff * bg::area(grid.polygons) / bg::area(flower);
  CHECK(between < 1e-3);
  CHECK(std::abs(a - b) <= between + 1e-12);
}

TEST_CASE("section_error_2: 0 on the shape's own slices, the shift for a shifted copy") {
  const auto f = xsr::flower_shape();
  const auto lines = xsr::random_planes<2>(xsr::Box<2>(Eigen::Vector2d(-1.3, -1.3), Eigen::Vector2d(1.3, 1.3)), 12, 3);
  CHECK(xsr::section_error_2(f, xsr::slice_polygon(f, lines)) < 1e-12);

  // Horizontal lines: every interval end of the shifted disc moves by exactly the shift.
  const double d = 0.05;
  const auto s = xsr::slice_polygon(disc(1), {line({0, 0}, {0, 1}), line({0, 0.5}, {0, 1}), line({0, -0.8}, {0, 1})});
  CHECK(xsr::section_error_2(disc(1, d, 0), s) == doctest::Approx(d).epsilon(1e-9));
}

TEST_CASE("section_error_2: one side empty is measured to the domain's chord") {
  xsr::Sections<2> s;
  s.domain = xsr::Box<2>(Eigen::Vector2d(-2, -2), Eigen::Vector2d(2, 2));
  s.sections = xsr::slice_polygon(disc(1, 0, 0, 64), {line({0, 0}, {0, 1})}).sections;
  // R misses the line: the input ends ±1 are 1 from the chord's ends ±2.
  CHECK(xsr::section_error_2(xsr::MultiPolygon2{}, s) == doctest::Approx(1.0));
  // The input line is empty but R crosses it: a diagonal line, chord ends at ±2√2 along it.
  s.sections = {line({0, 0}, {1, 1})};
  CHECK(xsr::section_error_2(disc(1, 0, 0, 64), s) == doctest::Approx(2 * std::sqrt(2.0) - 1).epsilon(1e-9));
  // Both empty: nothing to compare.
  CHECK(xsr::section_error_2(xsr::MultiPolygon2{}, s) == 0.0);
}

TEST_CASE("metrics_3: identical meshes give 1, 1, 0; a scaled copy the cube, square and offset") {
  const xsr::TriangleMesh o = icosphere(3);
  const auto same = xsr::metrics_3(o, o);
  CHECK(same.volume_ratio == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(same.area_ratio == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(same.hausdorff < 1e-12);
  CHECK(std::isnan(same.section_error));

  // Scaling about the centre by k: V and A scale by k³ and k²; every vertex moves by (k − 1)·R
  // and no point of either mesh is farther than that from the other.
  const auto big = xsr::metrics_3(o, scaled(o, 1.1));
  CHECK(big.volume_ratio == doctest::Approx(1.331).epsilon(1e-9));
  CHECK(big.area_ratio == doctest::Approx(1.21).epsilon(1e-9));
  CHECK(big.hausdorff * diagonal(o) == doctest::Approx(0.1).epsilon(1e-3));

  // A shift by 0.15 along x: the Hausdorff distance is the shift (the two poles on x).
  const auto moved = xsr::metrics_3(o, scaled(o, 1.0, Eigen::RowVector3d(0.15, 0, 0)));
  CHECK(moved.volume_ratio == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(moved.hausdorff * diagonal(o) == doctest::Approx(0.15).epsilon(1e-2));

  // The same pair far from the origin (survey coordinates, 3e8 away) measures the same: a
  // volume summed from the origin would cancel to nothing there.
  const Eigen::RowVector3d far(3e8, -2e8, 1e8);
  const auto distant = xsr::metrics_3(scaled(o, 1.0, far), scaled(o, 1.1, far));
  CHECK(distant.volume_ratio == doctest::Approx(1.331).epsilon(1e-6));
  CHECK(distant.area_ratio == doctest::Approx(1.21).epsilon(1e-6));
  CHECK(distant.hausdorff * diagonal(o) == doctest::Approx(0.1).epsilon(1e-3));
}

TEST_CASE("metrics_3: the same pair measures the same every time") {
  // Sampled points decide d̂_H, so every sample must come from a seeded generator: the edges'
  // too, which CGAL samples with its default one whatever the seed passed (on this pair d̂_H
  // moved in its third figure from one call to the next).
  const xsr::TriangleMesh femur = xsr::read_mesh(std::string(XSR_DATA_DIR) + "/meshes/femur.off");
  xsr::Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  xsr::Options o;
  o.resolution = 48;
  const xsr::Result<3> r = xsr::reconstruct<3>(xsr::slice_mesh(femur, xsr::parallel_planes<3>(box, 10)), o);
  xsr::TriangleMesh rec;
  rec.V = r.V;
  rec.F = r.F;
  const double first = xsr::metrics_3(femur, rec).hausdorff;
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    CGAL::get_default_random() = CGAL::Random(seed);   // whatever state the caller's generator is in
    CHECK(xsr::metrics_3(femur, rec).hausdorff == first);
  }
}

TEST_CASE("section_error_3: 0 on the mesh's own slices, about the offset for a scaled copy") {
  const xsr::TriangleMesh o = icosphere(3);
  const auto planes = xsr::random_planes<3>(xsr::Box<3>(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1)), 6, 11);
  const auto s = xsr::slice_mesh(o, planes);
  CHECK(xsr::section_error_3(o, s) < 1e-9);

  // Planes through the centre: R ∩ Π is the input contour scaled by 1.1, so every point moves
  // by 0.1 times its radius, which lies between the inscribed and circumscribed radii.
  std::vector<xsr::Section<3>> central = planes;
  for (auto& p : central) p.origin.setZero();
  const auto c = xsr::slice_mesh(o, central);
  double rmin = 1, rmax = 0;
  for (const auto& sec : c.sections)
    for (const auto& ring : sec.contours) {
      rmin = std::min(rmin, ring.rowwise().norm().minCoeff());
      rmax = std::max(rmax, ring.rowwise().norm().maxCoeff());
    }
  const double L = max_edge(o), sag = 1 - std::sqrt(1 - L * L / 4);
  const double e = xsr::section_error_3(scaled(o, 1.1), c);
  CHECK(e <= 0.1 * rmax + 1e-9);
  CHECK(e >= 0.1 * (rmin - sag) - 1e-9);
}

TEST_CASE("section_error_3: one side empty is measured to the boundary of the domain's cut") {
  const xsr::TriangleMesh o = icosphere(3);
  xsr::Section<3> z;
  z.origin.setZero();
  z.normal = Eigen::Vector3d::UnitZ();
  xsr::Sections<3> s = xsr::slice_mesh(o, {z});
  s.domain = xsr::Box<3>(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2));
  // R moved off the plane: a contour point (x, y) is min(2 − |x|, 2 − |y|) from the square's
  // sides; on a circle of radius r that peaks at 45°, at 2 − r/√2, with 1 − sag <= r <= 1.
  const double L = max_edge(o), sag = 1 - std::sqrt(1 - L * L / 4);
  const double e = xsr::section_error_3(scaled(o, 1.0, Eigen::RowVector3d(0, 0, 10)), s);
  CHECK(e <= 2 - (1 - sag) / std::sqrt(2.0) + 1e-9);
  CHECK(e >= 2 - 1 / std::sqrt(2.0) - 0.01);  // the sample nearest 45° is a step away at most
  // Nothing on either side: 0.
  s.sections[0].contours.clear();
  CHECK(xsr::section_error_3(scaled(o, 1.0, Eigen::RowVector3d(0, 0, 10)), s) == 0.0);
}

// A component that no hyperplane cuts is not supported by the sections; one that a hyperplane
// crosses, or touches at a vertex, is.
TEST_CASE("unsupported_components_3: spheres that no plane cuts are counted, cut or touched ones are not") {
  const xsr::TriangleMesh a = icosphere(2);
  xsr::TriangleMesh two;   // the unit sphere twice, the copy moved by (3, 0, 0)
  two.V.resize(2 * a.V.rows(), 3);
  two.F.resize(2 * a.F.rows(), 3);
  two.V << a.V, a.V.rowwise() + Eigen::RowVector3d(3, 0, 0);
  two.F << a.F, a.F.array() + int(a.V.rows());
  auto plane = [](double x) {
    xsr::Section<3> s;
    s.origin = xsr::Vec<3>(x, 0, 0);
    s.normal = xsr::Vec<3>::UnitX();
    return s;
  };
  xsr::Sections<3> S;
  S.sections = {plane(0.2)};   // through the first sphere only
  CHECK(xsr::unsupported_components_3(two, S) == 1);
  S.sections.push_back(plane(3.0));
  CHECK(xsr::unsupported_components_3(two, S) == 0);
  S.sections = {plane(1.5)};   // between them
  CHECK(xsr::unsupported_components_3(two, S) == 2);
  S.sections = {plane(a.V.col(0).maxCoeff())};   // touching the first at its vertex
  CHECK(xsr::unsupported_components_3(two, S) == 1);
}

TEST_CASE("unsupported_components_2: discs that no line cuts are counted") {
  xsr::MultiPolygon2 two = disc(1.0, 0, 0, 64);
  const xsr::MultiPolygon2 b = disc(1.0, 5, 0, 64);
  two.push_back(b.front());
  xsr::Section<2> line;
  line.normal = xsr::Vec<2>::UnitX();
  line.origin = xsr::Vec<2>(0.5, 0);
  xsr::Sections<2> S;
  S.sections = {line};
  CHECK(xsr::unsupported_components_2(two, S) == 1);
  line.origin = xsr::Vec<2>(2.5, 0);
  S.sections = {line};
  CHECK(xsr::unsupported_components_2(two, S) == 2);
}
