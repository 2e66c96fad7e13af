// The one-call API of <xsr/xsr.h>, used as a program would use it: read, reconstruct, write,
// read back; options refused by their Options name; warnings and progress through the callbacks.
#include <doctest/doctest.h>

#include <xsr/xsr.h>

#include <cmath>
#include <filesystem>

#include "mesh_checks.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;

namespace {

const double pi = std::acos(-1.0);

// A sphere of radius 1 cut by three orthogonal planes through its centre.
xsr::Sections<3> sphere_sections(int samples = 48) {
  xsr::Sections<3> S;
  for (int axis = 0; axis < 3; ++axis) {
    xsr::Section<3> s;
    s.normal = xsr::Vec<3>::Unit(axis);
    const xsr::Vec<3> u = xsr::Vec<3>::Unit((axis + 1) % 3), v = xsr::Vec<3>::Unit((axis + 2) % 3);
    xsr::Points<3> c(samples, 3);
    for (int i = 0; i < samples; ++i) c.row(i) = (std::cos(2 * pi * i / samples) * u + std::sin(2 * pi * i / samples) * v).transpose();
    s.contours.push_back(c);
    S.sections.push_back(s);
  }
  return S;
}

// A disc of radius 1 cut by k lines through its centre.
xsr::Sections<2> disc_sections(int k) {
  xsr::Sections<2> S;
  for (int i = 0; i < k; ++i) {
    const double a = pi * i / k;
    xsr::Section<2> s;
    s.normal = xsr::Vec<2>(-std::sin(a), std::cos(a));
    xsr::Points<2> c(2, 2);
    c << -std::cos(a), -std::sin(a), std::cos(a), std::sin(a);
    s.contours.push_back(c);
    S.sections.push_back(s);
  }
  return S;
}

std::string scratch(const std::string& name) {
  static const xsr::test::ScratchDir dir("xsr_api");
  return (dir.path() / name).string();
}

}  // namespace

TEST_CASE("xsr.h: read, reconstruct, write and read back a surface; the mesh is closed and outward") {
  const std::string in = scratch("sphere.json"), out = scratch("sphere.off");
  xsr::write_sections(in, sphere_sections());
  const xsr::Sections<3> S = xsr::read_sections<3>(in);
  CHECK(S.source == in);
  REQUIRE(S.sections.size() == 3);
  xsr::Options o;
  o.resolution = 32;
  const xsr::Result<3> r = xsr::reconstruct(S, o);
  REQUIRE(r.F.rows() > 0);
  CHECK(r.V.cols() == 3);
  CHECK(r.F.cols() == 3);
  CHECK(r.N.rows() == r.V.rows());
  CHECK(r.F.minCoeff() >= 0);
  CHECK(r.F.maxCoeff() < r.V.rows());
  const xsr::TriangleMesh mesh = xsr::test::mesh_of(r);
  CHECK(xsr::test::closed_oriented_manifold(mesh));
  const double volume = xsr::test::mesh_volume(mesh);
  CHECK(volume > 0);   // outward: positive volume
  CHECK(volume < 4.0 / 3.0 * pi * 1.1);
  CHECK(r.grid.valid());
  CHECK(r.grid.value(((r.grid.size.array() - 1) / 2).matrix()) > 0);   // inside near the centre
  CHECK(r.timings.cells == 8);
  // Sparse by default: some samples summed, not all.
  CHECK(r.timings.evaluate.points > 0);
  CHECK(r.timings.evaluate.points < r.grid.count());
  xsr::write_mesh(out, r.V, r.F);
  const xsr::TriangleMesh back = xsr::read_mesh(out);
  CHECK(back.F.rows() == r.F.rows());
  CHECK((Eigen::MatrixXd(back.V) - r.V).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("xsr.h: a curve from lines has V, E with the interior on the left and the polygons") {
  xsr::Options o;
  o.resolution = 96;
  const xsr::Result<2> r = xsr::reconstruct(disc_sections(8), o);
  REQUIRE(r.E.rows() > 0);
  CHECK(r.E.rows() == r.V.rows());   // closed rings: as many edges as vertices
  double area = 0;
  for (int e = 0; e < r.E.rows(); ++e) {
    const Eigen::RowVector2d p = r.V.row(r.E(e, 0)), q = r.V.row(r.E(e, 1));
    area += 0.5 * (p.x() * q.y() - q.x() * p.y());
  }
  CHECK(area == doctest::Approx(xsr::bg::area(r.polygons)).epsilon(1e-12));
  CHECK(area == doctest::Approx(pi).epsilon(0.1));   // positive: the interior is on the left
}

TEST_CASE("xsr.h: warnings reach the callback as they arise and the result lists them all") {
  xsr::Sections<2> S = disc_sections(2);
  S.sections.push_back(S.sections[0]);   // given twice: merged, with a warning
  std::vector<std::string> seen, events;   // events: warnings and progress, in the order they came
  xsr::Options o;
  o.resolution = 32;
  o.warning = [&](const std::string& m) {
    seen.push_back(m);
    events.push_back("warning");
  };
  o.progress = [&](const std::string& stage, double) { events.push_back(stage); };
  const xsr::Result<2> r = xsr::reconstruct(S, o);
  REQUIRE(!r.warnings.empty());
  CHECK(seen == r.warnings);
  CHECK(r.warnings[0].find("merged") != std::string::npos);
  // As they arise: the merge's warning comes before the sampling reports its progress.
  REQUIRE(!events.empty());
  CHECK(events.front() == "warning");
  CHECK(events.back() != "warning");
  // without a callback nothing is lost either
  o.warning = nullptr;
  CHECK(xsr::reconstruct(S, o).warnings == r.warnings);
}

TEST_CASE("xsr.h: progress is reported, ending at 1") {
  xsr::Options o;
  o.resolution = 24;
  double last = -1;
  int calls = 0;
  o.progress = [&](const std::string& stage, double f) {
    CHECK(stage == "interpolation");
    CHECK(f >= 0.0);
    CHECK(f <= 1.0);
    last = f;
    ++calls;
  };
  xsr::reconstruct(sphere_sections(), o);
  CHECK(calls > 0);
  CHECK(last == doctest::Approx(1.0));
}

TEST_CASE("xsr.h: bad options and bad sections throw InputError naming the option or the section") {
  const xsr::Sections<3> S = sphere_sections();
  auto where = [&](xsr::Options o) {
    try {
      xsr::reconstruct(S, o);
    } catch (const xsr::InputError& e) {
      return e.where;
    }
    return std::string("(nothing thrown)");
  };
  xsr::Options o;
  o.resolution = 1;
  CHECK(where(o) == "resolution");
  o = {};
  o.max_cells = 0;
  CHECK(where(o) == "max_cells");
  o = {};
  o.max_memory_mib = 0.001;
  CHECK(where(o) == "resolution");   // the grid over the limit: the resolution is what to lower
  o = {};
  o.threads = -1;
  CHECK(where(o) == "threads");
  o = {};
  o.spacing = std::nan("");
  CHECK(where(o) == "spacing");
  o = {};
  o.plane_tolerance = 0;
  CHECK(where(o) == "plane_tolerance");
  o = {};
  o.contour_tolerance = -1e-4;
  CHECK(where(o) == "contour_tolerance");
  CHECK_THROWS_WITH_AS(xsr::parse_backend("gpu"), "backend: unknown value 'gpu' (expected cpu or opencl)",
                       xsr::InputError);
  xsr::Sections<3> off = S;
  off.sections[1].contours[0](3, 1) += 0.1;   // a point off its plane
  try {
    xsr::reconstruct(off);
    FAIL("no error");
  } catch (const xsr::InputError& e) {
    CHECK(e.where == "section 1, contour 0");
    CHECK(std::string(e.what()).find("off the plane") != std::string::npos);
  }
}

TEST_CASE("xsr.h: the backend is a run-time value; without OpenCL it is a clear refusal") {
  xsr::Options o;
  o.resolution = 16;
  o.backend = xsr::Backend::opencl;
#ifdef XSR_WITH_OPENCL
  const xsr::Result<2> r = xsr::reconstruct(disc_sections(3), o);
  CHECK(r.timings.evaluate.device.rfind("opencl", 0) == 0);
#else
  try {
    xsr::reconstruct(disc_sections(3), o);
    FAIL("no error");
  } catch (const xsr::InputError& e) {
    CHECK(e.where == "backend");
    CHECK(std::string(e.what()).find("no OpenCL") != std::string::npos);
  }
#endif
}
