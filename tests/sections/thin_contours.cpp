// thin_contours (Options::contour_tolerance): a contour keeps the fewest of its own points that
// leave every dropped point within the tolerance, keeps the points other contours share and the
// segments across common lines, and never comes to meet itself or another contour.
#include <doctest/doctest.h>

#include <xsr/xsr.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>
#include "analytic_sections.h"
#include "xsr/core/planar.h"
#include "xsr/eval/metrics.h"
#include "xsr/sections/contour_crossings.h"
#include "xsr/sections/thin_contours.h"

using namespace xsr;

namespace {

const double pi = std::acos(-1.0);

// m points of the curve r(t) = radius (1 + wobble sin 5t) about (cx, cy) in the plane z = z.
Points<3> dense_contour(int m, double radius, double z, double cx = 0.0, double cy = 0.0, double wobble = 0.1) {
  Points<3> P(m, 3);
  for (int i = 0; i < m; ++i) {
    const double t = 2 * pi * i / m, r = radius * (1 + wobble * std::sin(5 * t));
    P.row(i) << cx + r * std::cos(t), cy + r * std::sin(t), z;
  }
  return P;
}

Section<3> plane_z(double z, std::vector<Points<3>> contours) {
  Section<3> s;
  s.origin = Vec<3>(0, 0, z);
  s.normal = Vec<3>::UnitZ();
  s.contours = std::move(contours);
  return s;
}

double point_segment(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b) {
  const Vec<3> d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

// The largest distance from a point of `given` to the closed polygon `thinned`.
double largest_gap(const Points<3>& given, const Points<3>& thinned) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < given.rows(); ++i) {
    double best = INFINITY;
    for (Eigen::Index k = 0; k < thinned.rows(); ++k)
      best = std::min(best, point_segment(given.row(i).transpose(), thinned.row(k).transpose(),
                                          thinned.row((k + 1) % thinned.rows()).transpose()));
    worst = std::max(worst, best);
  }
  return worst;
}

// The row of `given` that p is, bit for bit; -1 if none.
Eigen::Index row_of(const Points<3>& given, const Vec<3>& p) {
  for (Eigen::Index i = 0; i < given.rows(); ++i)
    if (given(i, 0) == p[0] && given(i, 1) == p[1] && given(i, 2) == p[2]) return i;
  return -1;
}

// Where the closed polygon P crosses the plane x = x0: the crossing points of its segments.
std::vector<Vec<3>> crossings_x(const Points<3>& P, double x0) {
  std::vector<Vec<3>> out;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Vec<3> a = P.row(i).transpose(), b = P.row((i + 1) % P.rows()).transpose();
    if ((a.x() - x0) * (b.x() - x0) < 0.0) out.push_back(a + (x0 - a.x()) / (b.x() - a.x()) * (b - a));
  }
  return out;
}

}  // namespace

TEST_CASE("thin_contours: a dense contour keeps a few of its own points, every dropped one within the tolerance") {
  Sections<3> S;
  S.sections.push_back(plane_z(0.0, {dense_contour(3000, 1.0, 0.0)}));
  const Points<3> given = S.sections[0].contours[0];
  const double tol = 1e-3;
  const ThinningStats st = thin_contours(S, tol, 1e-9);
  const Points<3>& thin = S.sections[0].contours[0];
  CHECK(st.points_before == 3000);
  CHECK(st.points_after == std::size_t(thin.rows()));
  CHECK(st.kept == 0);
  CHECK(thin.rows() >= 3);
  CHECK(thin.rows() < 200);   // a smooth curve of length about 6.5 and curvature below 4
  CHECK(largest_gap(given, thin) <= tol * (1 + 1e-9));
  // Nearly tight: a tenth of the tolerance would keep many more points.
  Sections<3> finer;
  finer.sections.push_back(plane_z(0.0, {given}));
  thin_contours(finer, 0.1 * tol, 1e-9);
  CHECK(finer.sections[0].contours[0].rows() > 2 * thin.rows());
  // The points kept are given ones, in their order, bit for bit.
  Eigen::Index last = -1;
  for (Eigen::Index k = 0; k < thin.rows(); ++k) {
    const Eigen::Index r = row_of(given, thin.row(k).transpose());
    REQUIRE(r >= 0);
    CHECK(r > last);
    last = r;
  }
}

TEST_CASE("thin_contours: points another contour shares, and the segments across a common line, stay") {
  // Two dense half-discs of one plane that share their diameter (its 201 points), and a second
  // plane x = 0.3 through both.
  const int m = 1000;
  Points<3> left(m + 201 - 2, 3), right(m + 201 - 2, 3);
  Eigen::Index k = 0;
  for (int i = 0; i <= 200; ++i) left.row(k++) << 0.0, 1.0 - i / 100.0, 0.0;      // down the diameter
  for (int i = 1; i < m - 1; ++i) {
    const double t = -pi / 2 - pi * i / (m - 1);                                  // round the left
    left.row(k++) << std::cos(t), std::sin(t), 0.0;
  }
  REQUIRE(k == left.rows());
  k = 0;
  for (int i = 200; i >= 0; --i) right.row(k++) << 0.0, 1.0 - i / 100.0, 0.0;     // up the same points
  for (int i = 1; i < m - 1; ++i) {
    const double t = pi / 2 - pi * i / (m - 1);                                   // round the right
    right.row(k++) << std::cos(t), std::sin(t), 0.0;
  }
  Sections<3> S;
  S.sections.push_back(plane_z(0.0, {left, right}));
  S.sections[0].origin = Vec<3>(0.4, -0.7, 0.0);   // any point of the plane: not the frame's origin
  S.sections[0].labels = {1, 2};
  Section<3> across;
  across.origin = Vec<3>(0.3, 0, 0);
  across.normal = Vec<3>::UnitX();
  S.sections.push_back(across);
  const std::vector<Vec<3>> before = crossings_x(right, 0.3);
  REQUIRE(before.size() == 2);
  const ThinningStats st = thin_contours(S, 1e-2, 1e-9);
  CHECK(st.kept == 0);
  CHECK(st.points_after < st.points_before / 4);
  for (int i = 0; i <= 200; ++i) {   // the shared diameter: every point in both
    CHECK(row_of(S.sections[0].contours[0], Vec<3>(0.0, 1.0 - i / 100.0, 0.0)) >= 0);
    CHECK(row_of(S.sections[0].contours[1], Vec<3>(0.0, 1.0 - i / 100.0, 0.0)) >= 0);
  }
  const std::vector<Vec<3>> after = crossings_x(S.sections[0].contours[1], 0.3);
  REQUIRE(after.size() == 2);
  for (int i = 0; i < 2; ++i) CHECK((after[std::size_t(i)] - before[std::size_t(i)]).norm() == 0.0);
}

TEST_CASE("thin_contours: a contour that would come to cross another keeps every point") {
  // A disc's dense outline and a hole just inside it: the outline's chords cut inside the circle
  // by up to the tolerance, through the hole (at other angles: its own chords do not follow).
  // A third, lone contour is thinned as usual.
  const double tol = 1e-3;
  Sections<3> S;
  S.sections.push_back(plane_z(0.0, {dense_contour(2000, 1.0, 0.0, 0.0, 0.0, 0.0),
                                      dense_contour(1777, 1.0 - 0.05 * tol, 0.0, 0.0, 0.0, 0.0),
                                      dense_contour(2000, 0.3, 0.0, 3.0, 0.0)}));
  std::vector<Points<3>> given = S.sections[0].contours;
  const ThinningStats st = thin_contours(S, tol, 1e-9);
  CHECK(st.kept >= 1);
  CHECK(S.sections[0].contours[2].rows() < 100);
  Vec<3> u, v;
  plane_frame(Vec<3>::UnitZ(), u, v);
  CHECK(contour_crossings(to_frame(S.sections[0].contours, u, v), true).empty());
  // A kept contour is the given one, exactly.
  for (std::size_t c = 0; c < 2; ++c)
    if (S.sections[0].contours[c].rows() == given[c].rows()) CHECK(S.sections[0].contours[c] == given[c]);
}

TEST_CASE("thin_contours: the surface normals follow the points kept") {
  Section<3> s = plane_z(0.5, {dense_contour(1500, 0.8, 0.5)});
  Points<3> N(1500, 3);
  for (int i = 0; i < 1500; ++i) N.row(i) << std::cos(i * 0.01), std::sin(i * 0.01), 0.0;
  s.surface_normals = {N};
  Sections<3> S;
  S.sections.push_back(s);
  const Points<3> given = s.contours[0];
  thin_contours(S, 1e-3, 1e-9);
  const Points<3>& thin = S.sections[0].contours[0];
  REQUIRE(S.sections[0].surface_normals[0].rows() == thin.rows());
  CHECK(thin.rows() < 1500);
  for (Eigen::Index k = 0; k < thin.rows(); ++k) {
    const Eigen::Index r = row_of(given, thin.row(k).transpose());
    REQUIRE(r >= 0);
    CHECK(S.sections[0].surface_normals[0].row(k) == N.row(r));
  }
}

TEST_CASE("reconstruct: contour_tolerance thins dense contours; the surface stays as close to the shape, within it of them") {
  // A sphere of radius 1 by 4 parallel planes and one oblique plane, 4000 points per contour.
  Sections<3> S;
  for (double z : {-0.6, -0.2, 0.2, 0.6}) S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0, 0, z), Vec<3>::UnitZ(), 4000));
  S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0.1, 0, 0), Vec<3>(1, 0, 0.4), 4000));
  Options o;
  o.resolution = 24;
  const Result<3> given = reconstruct(S, o);
  // 20 000 points over 1/30 of a spacing apart: the run says what the option would do.
  bool said = false;
  for (const std::string& w : given.warnings) said = said || w.find("contour_tolerance") != std::string::npos;
  CHECK(said);
  o.contour_tolerance = 1e-4;
  const Result<3> thin = reconstruct(S, o);
  for (const std::string& w : thin.warnings) CHECK(w.find("contour_tolerance") == std::string::npos);
  CHECK(thin.timings.boundary_vertices * 5 < given.timings.boundary_vertices);
  CHECK(thin.domain.min() == given.domain.min());   // the grid of the contours as given
  CHECK(thin.domain.max() == given.domain.max());
  // Against the sphere: the volume error and the distance to it no larger than with every point,
  // give or take a tenth of a grid spacing (the faces are meshed coarser, so the field moves).
  const double h = given.grid.spacing;
  auto radial = [](const Result<3>& r) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < r.V.rows(); ++i) worst = std::max(worst, std::abs(r.V.row(i).norm() - 1.0));
    return worst;
  };
  auto volume_error = [](const Result<3>& r) {
    double v = 0.0;
    for (Eigen::Index f = 0; f < r.F.rows(); ++f)
      v += Vec<3>(r.V.row(r.F(f, 0))).dot(Vec<3>(r.V.row(r.F(f, 1))).cross(Vec<3>(r.V.row(r.F(f, 2))))) / 6.0;
    return std::abs(v / (4.0 / 3.0 * pi) - 1.0);
  };
  CHECK(radial(thin) <= radial(given) + 0.1 * h);
  CHECK(volume_error(thin) <= volume_error(given) + 0.01);
  // The surface holds the thinned contours, so the given ones within the tolerance.
  TriangleMesh m;
  m.V = thin.V;
  m.F = thin.F;
  const double diagonal = thin.domain.diagonal().norm();
  const double e = section_error_3(m, S);
  CHECK(e <= 1e-4 * diagonal * 1.01);
  CHECK(e > 1e-3 * 1e-4 * diagonal);   // and they are thinned: not held to rounding any more
  // In 2D there is nothing to thin.
  Options o2;
  o2.contour_tolerance = 1e-4;
  Sections<2> D2;
  D2.sections.push_back(test::disc_section(Vec<2>::Zero(), 1.0, Vec<2>::Zero(), Vec<2>::UnitX()));
  CHECK_THROWS_AS(reconstruct(D2, o2), InputError);
}
