// Normals given with the sections (Section::surface_normals): the inward normals they are
// measured against, the gradient taken from them, how they follow repaired contours, and the
// checks that refuse inward normals and warn about odd ones.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>
#include "../io/sections_checks.h"
#include "xsr/sections/surface_normals.h"
#include "xsr/sections/validate_sections.h"

using namespace xsr;
using test::has;
using test::input_error;
using test::ring;
using test::square;

namespace {

Section<3> flat(std::vector<Points<3>> contours) {
  Section<3> s;
  s.normal = Vec<3>::UnitZ();
  s.contours = std::move(contours);
  return s;
}

// The direction from a contour's centre c to its point p, tilted by `tilt` out of the plane z = c.z.
Vec<3> tilted_outward(const Vec<3>& p, double tilt, const Vec<3>& c = Vec<3>::Zero()) {
  const Vec<3> out = Vec<3>(p.x() - c.x(), p.y() - c.y(), 0).normalized();
  return (std::cos(tilt) * out + std::sin(tilt) * Vec<3>::UnitZ()).normalized();
}

void give(Section<3>& s, double tilt) {
  s.surface_normals.clear();
  for (const Points<3>& C : s.contours) {
    Points<3> G(C.rows(), 3);
    const Vec<3> c = C.colwise().mean().transpose();
    for (Eigen::Index i = 0; i < C.rows(); ++i) G.row(i) = tilted_outward(C.row(i).transpose(), tilt, c).transpose();
    s.surface_normals.push_back(G);
  }
}

}  // namespace

TEST_CASE("inward_point_normals: bisectors into the region, of outer rings, holes and intervals") {
  const Points<3> outer = square(0, 0, 1, 0);
  const Points<3> hole = square(0, 0, 0.5, 0).colwise().reverse();
  const std::vector<Points<3>> A = inward_point_normals<3>(flat({outer, hole}));
  REQUIRE(A.size() == 2);
  for (Eigen::Index i = 0; i < 4; ++i) {
    // Outer ring: towards the centre; hole: away from it (into the ring between them).
    CHECK(A[0].row(i).isApprox(-outer.row(i).normalized()));
    CHECK(A[1].row(i).isApprox(hole.row(i).normalized()));
  }
  Section<2> line;
  line.normal = Vec<2>::UnitY();
  Points<2> I(2, 2);
  I << 3, 0, 1, 0;
  line.contours.push_back(I);
  const std::vector<Points<2>> B = inward_point_normals<2>(line);
  CHECK(B[0].row(0).isApprox(Eigen::RowVector2d(-1, 0)));
  CHECK(B[0].row(1).isApprox(Eigen::RowVector2d(1, 0)));
}

TEST_CASE("gradient_from_normal: minus the normal across the contour, with the estimate's floor") {
  const Vec<3> a = Vec<3>::UnitX(), N = Vec<3>::UnitZ();   // inward along x, the contour along y
  // Outward and tilted: its part along the contour (y) is dropped.
  const Vec<3> n = Vec<3>(-0.6, 0.3, 0.7).normalized();
  const Vec<3> g = gradient_from_normal<3>(n, a, N);
  CHECK(g.norm() == doctest::Approx(1.0));
  CHECK(g.y() == doctest::Approx(0.0));
  CHECK(g.x() / -g.z() == doctest::Approx(0.6 / 0.7));
  // Nearly along the plane's normal, or leaning inwards: at least 0.2 along a, the tilt's sign kept.
  const Vec<3> up = gradient_from_normal<3>(Vec<3>(0.1, 0, 1).normalized(), a, N);
  CHECK(up.x() == doctest::Approx(0.2));
  CHECK(up.z() == doctest::Approx(-std::sqrt(0.96)));
  // Along the contour: the in-plane normal.
  CHECK(gradient_from_normal<3>(Vec<3>(0.05, 1, 0).normalized(), a, N) == a);
}

TEST_CASE("carry_surface_normals: repaired contours take the normals of the nearest points") {
  Section<3> before = flat({square(0, 0, 1, 0)});
  give(before, 0.3);
  // The same square from another corner, the other way round, with its edges' midpoints.
  Section<3> after = flat({ring({{1, 1, 0}, {0, 1, 0}, {-1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {0, -1, 0}, {1, -1, 0}, {1, 0, 0}})});
  carry_surface_normals(before, after);
  REQUIRE(after.surface_normals.size() == 1);
  const Points<3>& G = after.surface_normals[0];
  REQUIRE(G.rows() == 8);
  for (Eigen::Index i = 0; i < 8; i += 2)   // the corners: their own normals
    CHECK(G.row(i).isApprox(tilted_outward(after.contours[0].row(i).transpose(), 0.3).transpose()));
  // A midpoint: the unit mean of its edge's two corners' normals.
  const Vec<3> mid = (tilted_outward(Vec<3>(1, 1, 0), 0.3) + tilted_outward(Vec<3>(-1, 1, 0), 0.3)).normalized();
  CHECK(G.row(1).isApprox(mid.transpose()));
  before.surface_normals.clear();
  carry_surface_normals(before, after);
  CHECK(after.surface_normals.empty());
}

TEST_CASE("validate_sections: surface normals are made unit, carried through a repair, and checked") {
  // A bow tie (crossing itself) next to a square: the repair splits the bow tie into two triangles.
  Sections<3> S;
  S.sections.push_back(flat({ring({{-3, -1, 0}, {-1, 1, 0}, {-1, -1, 0}, {-3, 1, 0}}), square(3, 0, 1, 0)}));
  give(S.sections[0], 0.2);
  S.sections[0].surface_normals[1] *= 2.0;   // not unit: made unit
  Section<3> other = flat({square(0, 0, 1, 1)});
  other.origin = Vec<3>(0, 0, 1);
  give(other, 0.2);
  S.sections.push_back(other);
  const Section<3> given = S.sections[0];
  std::vector<std::string> warnings;
  validate_sections<3>(S, "t.json", {}, [&](const std::string& w) { warnings.push_back(w); });
  const Section<3>& s = S.sections[0];
  REQUIRE(s.contours.size() == 3);
  REQUIRE(s.surface_normals.size() == 3);
  int kept = 0;   // repaired points where a given point was: its normal, made unit
  for (std::size_t c = 0; c < 3; ++c) {
    REQUIRE(s.surface_normals[c].rows() == s.contours[c].rows());
    for (Eigen::Index i = 0; i < s.contours[c].rows(); ++i) {
      CHECK(s.surface_normals[c].row(i).norm() == doctest::Approx(1.0));
      for (std::size_t d = 0; d < given.contours.size(); ++d)
        for (Eigen::Index j = 0; j < given.contours[d].rows(); ++j)
          if ((given.contours[d].row(j) - s.contours[c].row(i)).norm() < 1e-12) {
            ++kept;
            CHECK((s.surface_normals[c].row(i) - given.surface_normals[d].row(j).normalized()).norm() < 1e-12);
          }
    }
  }
  CHECK(kept == 8);   // the bow tie's 4 corners and the square's 4

  // One normal per point, finite and non-zero.
  Sections<3> bad = S;
  bad.sections[1].surface_normals[0].conservativeResize(3, 3);
  CHECK(has(input_error([&] { validate_sections<3>(bad, "t.json", {}, [](const std::string&) {}); }),
            "t.json: section 1, contour 0: 3 surface normals for 4 points"));
  bad = S;
  bad.sections[1].surface_normals[0].row(2).setZero();
  CHECK(has(input_error([&] { validate_sections<3>(bad, "t.json", {}, [](const std::string&) {}); }),
            "section 1, contour 0: the normal at point 2 is zero"));
  bad = S;
  bad.sections[1].surface_normals.push_back(bad.sections[1].surface_normals[0]);
  CHECK(has(input_error([&] { validate_sections<3>(bad, "t.json", {}, [](const std::string&) {}); }),
            "section 1: 2 lists of surface normals for 1 contours"));

  // Inward normals everywhere: a convention, refused. A few: one warning naming their sections.
  Sections<3> in;
  in.sections.push_back(flat({square(0, 0, 1, 0)}));
  give(in.sections[0], 0.2);
  in.sections[0].surface_normals[0] *= -1.0;
  CHECK(has(input_error([&] { validate_sections<3>(in, "t.json", {}, [](const std::string&) {}); }),
            "t.json: 4 of the sections' 4 surface normals point into their section's region"));
  Sections<3> few;
  few.sections = {flat({square(0, 0, 1, 0)}), other};
  give(few.sections[0], 0.2);
  few.sections[1].surface_normals[0].row(1) = Eigen::RowVector3d(1, 1, 0).normalized();   // along the contour
  few.sections[1].surface_normals[0].row(2) *= -1.0;                                      // inwards
  warnings.clear();
  validate_sections<3>(few, "t.json", {}, [&](const std::string& w) { warnings.push_back(w); });
  REQUIRE(warnings.size() == 1);
  INFO(warnings[0]);
  CHECK(has(warnings[0], "t.json: of the sections' 8 surface normals, 1 lean into their section's region and 1 lie "
                         "along their contour (in section(s) 1; "
                         "the first at section 1, contour 0, point 1)"));
}
