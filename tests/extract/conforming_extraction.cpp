#include "xsr/extract/conforming_extraction.h"

#include <doctest/doctest.h>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "../analytic_sections.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {

// How many interval ends of S are no vertex of r (within eps).
int missing_ends(const Sections<2>& S, const Result<2>& r, double eps) {
  int missing = 0;
  for (const auto& s : S.sections)
    for (const auto& P : s.contours)
      for (int e = 0; e < 2; ++e) {
        double best = 1e300;
        for (int v = 0; v < r.V.rows(); ++v) best = std::min(best, (r.V.row(v) - P.row(e)).norm());
        missing += best > eps;
      }
  return missing;
}

}  // namespace

// The disc through four lines, and a fifth line near its rim whose interval is about a tenth of
// a grid spacing long.
TEST_CASE("conforming_extraction_2: a disc from lines has a vertex at every interval end and crosses no line elsewhere") {
  for (int res : {8, 32, 256}) {
    CAPTURE(res);
    const double spacing = 2.0 * 1.1 / (res - 1), half = 0.05 * spacing;
    Sections<2> S;
    for (const auto& [o, n] : std::vector<std::pair<Vec<2>, Vec<2>>>{{{0, 0.1}, {0, 1}},
                                                                    {{0.2, 0}, {1, 0.1}},
                                                                    {{0, 0}, {1, 1}},
                                                                    {{0, 0.97}, {0, 1}},
                                                                    {{std::sqrt(1 - half * half), 0}, {1, 0}}}) {
      Section<2> s = test::disc_section(Vec<2>::Zero(), 1.0, o, n);
      if (!s.contours.empty()) S.sections.push_back(s);
    }
    REQUIRE(S.sections.size() == 5);
    Options o;
    o.resolution = res;
    const Result<2> r = reconstruct<2>(S, o);
    Options grid = o;
    grid.extraction = Extraction::grid;
    // Marching squares alone misses the interval ends (what this extraction is for).
    CHECK(missing_ends(S, reconstruct<2>(S, grid), 1e-9 * r.domain.diagonal().norm()) > 0);
    REQUIRE(r.V.rows() > 0);
    const double eps = 1e-9 * r.domain.diagonal().norm();
    for (const auto& s : S.sections) {
      const Hyperplane<2> h = s.hyperplane();
      for (const auto& P : s.contours)
        for (int e = 0; e < 2; ++e) {
          double best = 1e300;
          for (int v = 0; v < r.V.rows(); ++v) best = std::min(best, (r.V.row(v) - P.row(e)).norm());
          CHECK(best <= eps);
        }
      // Every output vertex on the line is an interval end; no output edge crosses the line.
      for (int v = 0; v < r.V.rows(); ++v) {
        if (std::abs(h.signedDistance(r.V.row(v).transpose())) > eps) continue;
        double best = 1e300;
        for (const auto& P : s.contours)
          for (int e = 0; e < 2; ++e) best = std::min(best, (r.V.row(v) - P.row(e)).norm());
        CHECK(best <= eps);
      }
      for (int e = 0; e < r.E.rows(); ++e) {
        const double da = h.signedDistance(r.V.row(r.E(e, 0)).transpose()), db = h.signedDistance(r.V.row(r.E(e, 1)).transpose());
        CHECK_FALSE(((da > eps && db < -eps) || (da < -eps && db > eps)));
      }
    }
    // The disc, and at the finer grids a thin lens around the short interval (the reconstructed
    // rim passes inside it): each passes through interval ends.
    CHECK(r.polygons.size() >= 1);
    for (const auto& poly : r.polygons) {
      int ends = 0;
      for (const auto& q : poly.outer())
        for (const auto& s : S.sections)
          for (const auto& P : s.contours)
            for (int e = 0; e < 2; ++e) ends += std::hypot(q.x() - P(e, 0), q.y() - P(e, 1)) <= eps;
      CHECK(ends >= 2);
    }
  }
}

// Where two lines' sections disagree at their crossing (one holds the point inside an interval,
// the other, empty, says outside) the votes cancel: the curve passes beside that point, and the
// pieces around it never touch there (found by the reconstruct fuzz harness).
TEST_CASE("conforming_extraction_2: lines that disagree at their crossing give valid polygons") {
  Sections<2> S;
  auto line = [](Vec<2> o, Vec<2> n, std::vector<std::array<double, 4>> intervals) {
    Section<2> s;
    s.origin = o;
    s.normal = n;
    for (const auto& i : intervals) {
      Points<2> P(2, 2);
      P << i[0], i[1], i[2], i[3];
      s.contours.push_back(P);
    }
    return s;
  };
  S.sections = {line({0, 0}, {1, 1}, {{-1, 1, -0.5, 0.5}, {0.5, -0.5, 1, -1}}),
                line({0, 0.2}, {0, 1}, {{-1, 0.2, 1, 0.2}}), line({0, 0.9}, {0, 1}, {})};
  for (int res = 8; res <= 12; ++res) {
    CAPTURE(res);
    Options o;
    o.resolution = res;
    const Result<2> r = reconstruct<2>(S, o);
    std::string why;
    CHECK_MESSAGE(bg::is_valid(r.polygons, why), why);
    CHECK(!r.polygons.empty());
  }
}
