#include "xsr/extract/remesh.h"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <doctest/doctest.h>
#include <string>
#include <vector>

#include "../analytic_sections.h"
#include "../mesh_checks.h"
#include "../test_meshes.h"
#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/eval/surface_mesh.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {
// run() throws an InputError that names the option remesh and says `why`.
template <typename Run>
void refused(Run&& run, const std::string& why) {
  try {
    run();
    FAIL("not refused");
  } catch (const InputError& e) {
    CHECK(e.where == "remesh");
    CHECK_MESSAGE(e.problem.find(why) != std::string::npos, e.problem);
  }
}
}  // namespace

TEST_CASE("remesh: the contours are kept, the slivers go") {
  const Sections<3> S = slice_mesh(test::icosphere(4), {test::plane_through({0.1, 0, 0}, {1, 0.2, 0.1}), test::plane_through({0, -0.2, 0.1}, {0.1, 1, -0.3}),
                                                        test::plane_through({0, 0, 0.3}, {-0.2, 0.3, 1}), test::plane_through({0, 0, -0.4}, {0, 0, 1})});
  Options o;
  o.resolution = 32;
  o.warning = [](const std::string&) {};
  const Result<3> plain = reconstruct<3>(S, o);
  o.remesh = 2.0 * plain.grid.spacing;
  const Result<3> even = reconstruct<3>(S, o);
  const TriangleMesh a = test::mesh_of(plain), b = test::mesh_of(even);
  CHECK(test::closed_oriented_manifold(b));
  CHECK(test::euler_characteristic(b) == 2);
  CHECK_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(to_surface_mesh(b)));
  const test::PlaneContact c = test::plane_contact(b, S, 1e-9 * even.domain.diagonal().norm());
  CHECK(c.missing_points == 0);
  CHECK(c.uncovered_segments == 0);
  CHECK(c.off_contour == 0);
  CHECK(c.flat_triangles == 0);
  CHECK(section_error_3(b, S) < 1e-12);
  const int before = count_slivers(a), after = count_slivers(b);
  CAPTURE(before);
  CAPTURE(after);
  CHECK(before > 0);
  CHECK(after * 3 < before);
  CHECK(std::abs(test::mesh_volume(b) / test::mesh_volume(a) - 1.0) < 0.01);
}

TEST_CASE("remesh: refused for curves and for several materials") {
  Options o;
  o.remesh = 0.1;
  Sections<2> lines;
  Section<2> l;
  l.normal = Vec<2>(0, 1);
  Points<2> P(2, 2);
  P << -1, 0, 1, 0;
  l.contours.push_back(P);
  lines.sections.push_back(l);
  refused([&] { reconstruct<2>(lines, o); }, "is for surfaces");
  Sections<3> labelled = slice_mesh(test::icosphere(3), {test::plane_through({0, 0, 0}, {0, 0, 1}), test::plane_through({0, 0, 0}, {1, 0, 0})});
  labelled.sections[0].labels.assign(labelled.sections[0].contours.size(), 2);
  labelled.sections[1].labels.assign(labelled.sections[1].contours.size(), 2);
  refused([&] { reconstruct<3>(labelled, o); }, "several materials");
  o.remesh = -1;
  refused([&] { check_options(o); }, "finite edge length");
}

TEST_CASE("remesh: an edge length too long or too short for the surface") {
  const Sections<3> S = slice_mesh(test::icosphere(3), {test::plane_through({0.1, 0, 0}, {1, 0.2, 0.1}), test::plane_through({0, 0, -0.3}, {0, 0, 1})});
  Options o;
  o.resolution = 24;
  std::vector<std::string> warnings;
  o.warning = [&](const std::string& w) { warnings.push_back(w); };
  const Result<3> plain = reconstruct<3>(S, o);
  const double diagonal = plain.domain.diagonal().norm();
  SUBCASE("longer than every patch rises: kept as extracted, and said") {
    warnings.clear();
    o.remesh = diagonal;
    const Result<3> r = reconstruct<3>(S, o);
    CHECK(r.F.rows() == plain.F.rows());
    CHECK(test::count_containing(warnings, "nothing was remeshed") == 1);
    RemeshStats st;
    remesh_holding_contours(test::mesh_of(plain), S, diagonal, 1e-9 * diagonal, &st);
    CHECK(st.patches >= 4);   // two planes cut the sphere into four patches, at least
    CHECK(st.low_patches == st.patches);
    CHECK(st.low_area == doctest::Approx(1.0));
  }
  SUBCASE("so short that the mesh would not fit in memory: refused before the remeshing") {
    o.remesh = 2e-4 * diagonal;   // some 6e7 triangles on this sphere, over 20 GiB
    refused([&] { reconstruct<3>(S, o); }, "over the limit");
    o.remesh = 1e-5 * diagonal;   // refused before the sampling
    refused([&] { reconstruct<3>(S, o); }, "at least 1e-4");
  }
}
