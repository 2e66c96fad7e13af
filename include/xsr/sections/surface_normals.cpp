#include "xsr/sections/surface_normals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"

namespace xsr {

template <>
std::vector<Points<3>> inward_point_normals<3>(const Section<3>& s) {
  const std::vector<std::vector<Vec<3>>> E = inward_edge_normals(s.contours, s.normal.normalized());
  std::vector<Points<3>> out;
  for (std::size_t c = 0; c < s.contours.size(); ++c) {
    const Eigen::Index m = s.contours[c].rows();
    Points<3> A(m, 3);
    for (Eigen::Index j = 0; j < m; ++j) {
      const Vec<3>& before = E[c][std::size_t((j + m - 1) % m)];
      const Vec<3>& after = E[c][std::size_t(j)];
      const Vec<3> w = before + after;
      A.row(j) = (w.norm() > 1e-12 ? Vec<3>(w.normalized()) : after).transpose();
    }
    out.push_back(std::move(A));
  }
  return out;
}

template <>
std::vector<Points<2>> inward_point_normals<2>(const Section<2>& s) {
  std::vector<Points<2>> out;
  for (const auto& c : s.contours) {
    const Vec<2> a = c.row(0).transpose(), b = c.row(1).transpose();
    const Vec<2> t = (b - a).norm() > 0 ? Vec<2>((b - a).normalized()) : Vec<2>::Zero();
    Points<2> A(2, 2);
    A.row(0) = t.transpose();
    A.row(1) = -t.transpose();
    out.push_back(std::move(A));
  }
  return out;
}

template <int D>
Vec<D> gradient_from_normal(const Vec<D>& n, const Vec<D>& a, const Vec<D>& N) {
  const double u = -n.dot(a), v = -n.dot(N);
  const double length = std::hypot(u, v);
  if (!(length >= 0.1) || !(a.squaredNorm() > 0)) return a;
  return tilted_gradient<D>(u / length, v / length, a, N);
}

template <int D>
void carry_surface_normals(const Section<D>& before, Section<D>& after) {
  after.surface_normals.clear();
  if (before.surface_normals.empty()) return;
  for (const Points<D>& P : after.contours) {
    Points<D> M(P.rows(), D);
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Vec<D> p = P.row(i).transpose();
      double best = std::numeric_limits<double>::infinity();
      Vec<D> n = Vec<D>::Zero();
      for (std::size_t c = 0; c < before.contours.size(); ++c) {
        const Points<D>& Q = before.contours[c];
        const Points<D>& G = before.surface_normals[c];
        const Eigen::Index m = Q.rows();
        // 3D: the closed polyline's edges; 2D: an interval's two ends.
        for (Eigen::Index j = 0; j < m; ++j) {
          const Eigen::Index k = D == 3 ? (j + 1) % m : j;
          const Vec<D> q0 = Q.row(j).transpose(), e = Q.row(k).transpose() - q0;
          const double L = e.squaredNorm();
          const double t = L > 0 ? std::clamp((p - q0).dot(e) / L, 0.0, 1.0) : 0.0;
          const double d = (q0 + t * e - p).norm();
          if (d < best) {
            best = d;
            n = ((1 - t) * G.row(j) + t * G.row(k)).transpose();
            if (!(n.norm() > 1e-12)) n = G.row(j).transpose();
          }
        }
      }
      M.row(i) = (n.norm() > 0 ? Vec<D>(n.normalized()) : n).transpose();
    }
    after.surface_normals.push_back(std::move(M));
  }
}

template <int D>
void check_surface_normals(Sections<D>& s, const std::string& file, double tol, const WarningCallback& warn) {
  std::size_t inward = 0, along = 0, total = 0;
  std::string first, sections;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    Section<D>& S = s.sections[k];
    if (S.surface_normals.empty()) continue;
    for (Points<D>& G : S.surface_normals)
      for (Eigen::Index i = 0; i < G.rows(); ++i) G.row(i) /= G.row(i).stableNorm();
    // The inward normals as the field sees them: repeated points count once.
    Section<D> R;
    R.normal = S.normal;
    std::vector<std::vector<Eigen::Index>> rows;
    for (const Points<D>& C : S.contours) {
      rows.push_back(distinct_point_rows<D>(C, tol));
      R.contours.push_back(C(rows.back(), Eigen::all));
    }
    const std::vector<Points<D>> A = inward_point_normals<D>(R);
    const Vec<D> N = S.normal.normalized();
    const std::size_t odd_before = inward + along;
    for (std::size_t c = 0; c < S.contours.size(); ++c)
      for (std::size_t j = 0; j < rows[c].size(); ++j) {
        const Vec<D> a = A[c].row(Eigen::Index(j)).transpose();
        if (!(a.squaredNorm() > 0)) continue;
        const Eigen::Index i = rows[c][j];
        const Vec<D> n = S.surface_normals[c].row(i).transpose();
        ++total;
        if (std::hypot(n.dot(a), n.dot(N)) < 0.1)
          ++along;
        else if (n.dot(a) > 0)
          ++inward;
        else
          continue;
        if (first.empty())
          first = "section " + std::to_string(k) + ", contour " + std::to_string(c) + ", point " + std::to_string(i);
      }
    if (inward + along > odd_before) sections += (sections.empty() ? "" : ", ") + std::to_string(k);
  }
  // Most normals pointing inwards is a convention (or contours the other way round), not noise.
  if (2 * inward > total)
    throw InputError(file, "", std::to_string(inward) + " of the sections' " + std::to_string(total) +
                                   " surface normals point into their section's region: normals must point out of "
                                   "the shape");
  if (inward + along) {
    std::ostringstream m;
    if (!file.empty()) m << file << ": ";
    m << "of the sections' " << total << " surface normals, " << inward << " lean into their section's region and "
      << along << " lie along their contour (in section(s) " << sections << "; the first at " << first
      << "): the gradient keeps at least 0.2 of its length out of the region there, and takes the in-plane normal "
         "where the normal lies along the contour";
    warn(m.str());
  }
}

template Vec<2> gradient_from_normal<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&);
template Vec<3> gradient_from_normal<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&);
template void carry_surface_normals<2>(const Section<2>&, Section<2>&);
template void carry_surface_normals<3>(const Section<3>&, Section<3>&);
template void check_surface_normals<2>(Sections<2>&, const std::string&, double, const WarningCallback&);
template void check_surface_normals<3>(Sections<3>&, const std::string&, double, const WarningCallback&);

}  // namespace xsr
