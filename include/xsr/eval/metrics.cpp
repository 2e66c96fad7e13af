#include "xsr/eval/metrics.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>

#include "xsr/core/error.h"
#include "xsr/core/mesh_components.h"
#include "xsr/eval/surface_mesh.h"
#include "xsr/eval/slice.h"

namespace xsr {
namespace {

using K = SurfaceKernel;
using Mesh = SurfaceMesh;
namespace PMP = CGAL::Polygon_mesh_processing;
constexpr double kInf = std::numeric_limits<double>::infinity();

Mesh nonempty_surface_mesh(const TriangleMesh& m, const char* what) {
  if (m.F.rows() == 0) throw InputError("", what, "empty mesh");
  return xsr::to_surface_mesh(m, what);
}

// In-hyperplane distance from p (on the hyperplane with unit normal n) to the boundary of
// box ∩ hyperplane: the box is an intersection of half-spaces, so it is the smallest slack,
// each measured along the hyperplane (|e_a projected| = sqrt(1 - n_a²)). 0 outside the box.
template <int D>
double depth_in_domain(const Vec<D>& p, const Vec<D>& n, const Box<D>& box) {
  double d = kInf;
  for (int a = 0; a < D; ++a) {
    const double c = std::sqrt(std::max(0.0, 1.0 - n[a] * n[a]));
    if (c < 1e-12) continue;  // that side is parallel to the hyperplane
    d = std::min({d, (p[a] - box.min()[a]) / c, (box.max()[a] - p[a]) / c});
  }
  return std::max(0.0, d);
}

void boundary_points(const MultiPolygon2& shape, double step, bg::model::multi_point<Point2>& out) {
  auto add = [&](const Polygon2::ring_type& r) {
    Polygon2::ring_type d;
    bg::densify(r, d, step);
    out.insert(out.end(), d.begin(), d.end());
  };
  for (const auto& p : shape) {
    add(p.outer());
    for (const auto& h : p.inners()) add(h);
  }
}

using Segments3 = std::vector<K::Segment_3>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, Segments3::const_iterator>>>;

std::vector<K::Point_3> sample(const Segments3& segs, double step) {
  std::vector<K::Point_3> out;
  for (const auto& s : segs) {
    const int n = std::max(1, int(std::ceil(std::sqrt(s.squared_length()) / step)));
    for (int i = 0; i < n; ++i) out.push_back(s.source() + (s.to_vector() * (double(i) / n)));
    out.push_back(s.target());
  }
  return out;
}

// max over samples of a of the distance to the segments of b.
double directed(const std::vector<K::Point_3>& a, const Segments3& b) {
  SegmentTree tree(b.begin(), b.end());
  tree.accelerate_distance_queries();
  double d2 = 0;
  for (const auto& p : a) d2 = std::max(d2, tree.squared_distance(p));
  return std::sqrt(d2);
}

// Area of the symmetric difference of two shapes, by Clipper on integer coordinates (2^-40 of
// their common box's size): exact, also where the two boundaries pass through the same points,
// as a reconstruction that holds its intervals does (Boost.Geometry's floating-point overlay
// returned a third of the true area lost on such a pair).
double symmetric_difference_area(const MultiPolygon2& a, const MultiPolygon2& b) {
  namespace cl = ClipperLib;
  bg::model::box<Point2> box;
  bg::envelope(a, box);
  if (!bg::is_empty(b)) bg::expand(box, bg::return_envelope<bg::model::box<Point2>>(b));
  const double cx = 0.5 * (box.min_corner().x() + box.max_corner().x()), cy = 0.5 * (box.min_corner().y() + box.max_corner().y());
  const double size = std::max(box.max_corner().x() - box.min_corner().x(), box.max_corner().y() - box.min_corner().y());
  const double q = (size > 0 ? size : 1.0) / double(std::int64_t(1) << 40);
  auto paths = [&](const MultiPolygon2& m) {
    cl::Paths out;
    for (const auto& poly : m)
      for (std::size_t r = 0; r <= poly.inners().size(); ++r) {
        const auto& ring = r == 0 ? poly.outer() : poly.inners()[r - 1];
        cl::Path path;
        for (std::size_t i = 0; i + 1 < ring.size(); ++i)   // closed rings: the last point repeats the first
          path.emplace_back(cl::cInt(std::llround((ring[i].x() - cx) / q)), cl::cInt(std::llround((ring[i].y() - cy) / q)));
        out.push_back(path);
      }
    return out;
  };
  cl::Clipper c;
  c.AddPaths(paths(a), cl::ptSubject, true);
  c.AddPaths(paths(b), cl::ptClip, true);
  cl::Paths x;
  c.Execute(cl::ctXor, x, cl::pftEvenOdd, cl::pftEvenOdd);
  double area = 0;
  for (const auto& p : x) area += cl::Area(p);
  return std::abs(area) * q * q;
}

}  // namespace

Metrics2 metrics_2(const MultiPolygon2& reference, const MultiPolygon2& reconstruction) {
  Metrics2 m;
  const double area = bg::area(reference);
  if (!(area > 0)) throw InputError("", "reference", "zero area");
  m.sym_diff = symmetric_difference_area(reference, reconstruction) / area;

  bg::model::box<Point2> bb;
  bg::envelope(reference, bb);
  const double diag = bg::distance(bb.min_corner(), bb.max_corner());
  bg::model::multi_point<Point2> a, b;
  boundary_points(reference, 1e-3 * diag, a);
  boundary_points(reconstruction, 1e-3 * diag, b);
  if (b.empty()) {
    m.hausdorff = kInf;
  } else {
    m.hausdorff = std::max(bg::discrete_hausdorff_distance(a, b), bg::discrete_hausdorff_distance(b, a)) / diag;
  }
  return m;
}

double section_error_2(const MultiPolygon2& reconstruction, const Sections<2>& s) {
  const Box<2> dom = s.domain ? *s.domain : default_domain(s);
  double err = 0;
  for (std::size_t li = 0; li < s.sections.size(); ++li) {
    const Section<2>& sec = s.sections[li];
    const Vec<2> n = sec.normal.normalized(), t(-n.y(), n.x());
    // The line's chord through the domain, as parameters along t from the origin.
    double lo = -kInf, hi = kInf;
    for (int a = 0; a < 2; ++a) {
      if (std::abs(t[a]) < 1e-15) {
        if (sec.origin[a] < dom.min()[a] || sec.origin[a] > dom.max()[a]) lo = kInf;
        continue;
      }
      double u = (dom.min()[a] - sec.origin[a]) / t[a], v = (dom.max()[a] - sec.origin[a]) / t[a];
      if (u > v) std::swap(u, v);
      lo = std::max(lo, u);
      hi = std::min(hi, v);
    }
    std::vector<double> er, es;
    if (lo < hi) {
      Section<2> line;
      line.origin = sec.origin;
      line.normal = n;
      const Sections<2> cut = slice_polygon(reconstruction, {line});
      for (const auto& c : cut.sections[0].contours) {
        const double a = std::max(lo, t.dot(c.row(0).transpose() - sec.origin));
        const double b = std::min(hi, t.dot(c.row(1).transpose() - sec.origin));
        if (a < b) er.insert(er.end(), {a, b});
      }
    }
    for (const auto& c : sec.contours)
      for (int k = 0; k < c.rows(); ++k) es.push_back(t.dot(c.row(k).transpose() - sec.origin));
    double e = 0;
    if (er.empty() != es.empty()) {
      for (double x : er.empty() ? es : er) e = std::max(e, depth_in_domain<2>(sec.origin + x * t, n, dom));
    } else {
      auto dir = [](const std::vector<double>& p, const std::vector<double>& q) {
        double d = 0;
        for (double x : p) {
          double m = kInf;
          for (double y : q) m = std::min(m, std::abs(x - y));
          d = std::max(d, m);
        }
        return d;
      };
      e = std::max(dir(er, es), dir(es, er));
    }
    err = std::max(err, e);
  }
  return err;
}

Metrics3 metrics_3(const TriangleMesh& reference, const TriangleMesh& reconstruction, const WarningCallback& warn) {
  // Both about the reference's centre: a volume is a sum of tetrahedra from the origin, which
  // cancel to nothing for a mesh far from it (a sphere and its copy scaled by 1.1, both 3e8 away:
  // volume ratio 0.857 for 1.331).
  auto about = [](TriangleMesh m, const Eigen::RowVector3d& c) {
    if (m.V.rows() > 0) m.V.rowwise() -= c;   // (an empty V may have no columns)
    return m;
  };
  const Eigen::RowVector3d centre = reference.V.rows() > 0
                                        ? Eigen::RowVector3d(0.5 * (reference.V.colwise().maxCoeff() + reference.V.colwise().minCoeff()))
                                        : Eigen::RowVector3d::Zero();
  const Mesh o = nonempty_surface_mesh(about(reference, centre), "reference");
  const Mesh r = nonempty_surface_mesh(about(reconstruction, centre), "reconstruction");
  Metrics3 m;
  const double ao = PMP::area(o), ar = PMP::area(r);
  if (!(ao > 0)) throw InputError("", "reference", "zero surface area");
  m.area_ratio = ar / ao;
  if (!CGAL::is_closed(o)) {
    warn("reference mesh is not closed: no volume ratio");
  } else if (!CGAL::is_closed(r)) {
    warn("reconstruction mesh is not closed: no volume ratio");
  } else {
    const double vo = PMP::volume(o);
    if (!(std::abs(vo) > 0)) throw InputError("", "reference", "zero volume");
    m.volume_ratio = PMP::volume(r) / vo;
  }
  const double diag = (reference.V.colwise().maxCoeff() - reference.V.colwise().minCoeff()).norm();
  const double h = 2e-3 * diag;
  auto np = [&](double area) {
    const auto n = std::size_t(std::clamp(area / (h * h), 1000.0, 2e5));
    return CGAL::parameters::number_of_points_on_faces(n).random_seed(0);
  };
  {
    // PMP samples the edges with CGAL's default generator (this thread's, seeded from the clock),
    // whatever random_seed says: d̂_H moved in its third figure from run to run. A generator of
    // fixed seed for the call; the caller's is put back after.
    const CGAL::Random callers = CGAL::get_default_random();
    CGAL::get_default_random() = CGAL::Random(0);
    m.hausdorff = PMP::approximate_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(o, r, np(ao), np(ar)) / diag;
    CGAL::get_default_random() = callers;
  }

  // Normals: each face of R against the face of O nearest its centroid, weighted by area.
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  const Tree tree(faces(o).first, faces(o).second, o);
  double angle = 0, cosine = 0, area = 0;
  for (const auto f : faces(r)) {
    const auto h = halfedge(f, r);
    const K::Point_3 a = r.point(source(h, r)), b = r.point(target(h, r)), c = r.point(target(next(h, r), r));
    const double w = std::sqrt(CGAL::squared_area(a, b, c));
    if (!(w > 0)) continue;
    const K::Vector_3 nr = PMP::compute_face_normal(f, r);
    const auto nearest = tree.closest_point_and_primitive(CGAL::centroid(a, b, c));
    const K::Vector_3 no = PMP::compute_face_normal(nearest.second, o);
    const double cs = std::clamp(nr * no, -1.0, 1.0);
    angle += w * std::acos(cs);
    cosine += w * cs;
    area += w;
  }
  m.normal_angle = area > 0 ? angle / area * 180.0 / std::acos(-1.0) : kInf;
  m.normal_consistency = area > 0 ? cosine / area : -1.0;
  return m;
}

double section_error_3(const TriangleMesh& reconstruction, const Sections<3>& s) {
  const Box<3> dom = s.domain ? *s.domain : default_domain(s);
  const double step = 1e-3 * dom.diagonal().norm();
  nonempty_surface_mesh(reconstruction, "reconstruction");   // the same checks as before
  auto pt = [](const Eigen::RowVector3d& p) { return K::Point_3(p.x(), p.y(), p.z()); };
  const double on = 1e-12 * dom.diagonal().norm();
  double err = 0;
  for (std::size_t pi = 0; pi < s.sections.size(); ++pi) {
    const Section<3>& sec = s.sections[pi];
    const Eigen::Vector3d n = sec.normal.normalized();
    // R ∩ Π triangle by triangle: vertices within `on` of Π count as on it, so an edge of R that
    // lies in Π (a surface that holds its contours exactly) is part of the cut.
    Segments3 sr, ss;
    const TriangleMesh& R = reconstruction;
    for (Eigen::Index f = 0; f < R.F.rows(); ++f) {
      Eigen::Vector3d x[3];
      double d[3];
      for (int c = 0; c < 3; ++c) {
        x[c] = R.V.row(R.F(f, c)).transpose();
        d[c] = n.dot(x[c] - sec.origin);
        if (std::abs(d[c]) <= on) d[c] = 0.0;
      }
      std::vector<Eigen::Vector3d> cut;
      for (int c = 0; c < 3; ++c) {
        const int e = (c + 1) % 3;
        if (d[c] == 0.0) cut.push_back(x[c]);
        if ((d[c] < 0 && d[e] > 0) || (d[c] > 0 && d[e] < 0)) cut.push_back(x[c] + d[c] / (d[c] - d[e]) * (x[e] - x[c]));
      }
      for (std::size_t a = 0; a < cut.size(); ++a)
        for (std::size_t b = a + 1; b < cut.size(); ++b)
          if (cut[a] != cut[b]) sr.emplace_back(pt(cut[a].transpose()), pt(cut[b].transpose()));
    }
    for (const auto& c : sec.contours)
      for (Eigen::Index i = 0; i < c.rows(); ++i) {
        const K::Point_3 a = pt(c.row(i)), b = pt(c.row((i + 1) % c.rows()));
        if (a != b) ss.emplace_back(a, b);
      }
    double e = 0;
    if (sr.empty() != ss.empty()) {
      for (const auto& p : sample(sr.empty() ? ss : sr, step))
        e = std::max(e, depth_in_domain<3>(Eigen::Vector3d(p.x(), p.y(), p.z()), n, dom));
    } else if (!sr.empty()) {
      e = std::max(directed(sample(sr, step), ss), directed(sample(ss, step), sr));
    }
    err = std::max(err, e);
  }
  return err;
}

namespace {

// Whether a component with these vertices meets any hyperplane of s.
template <int D, class Vertices>
bool cut_by_any(const Vertices& vertices, const Sections<D>& s, double tolerance) {
  for (const auto& section : s.sections) {
    const Hyperplane<D> h = section.hyperplane();
    bool below = false, above = false;
    for (const Vec<D>& x : vertices) {
      const double d = h.signedDistance(x);
      if (std::abs(d) <= tolerance) return true;
      (d < 0 ? below : above) = true;
      if (below && above) return true;
    }
  }
  return false;
}

}  // namespace

int unsupported_components_2(const MultiPolygon2& reconstruction, const Sections<2>& s) {
  const double tolerance = 1e-9 * (s.domain ? *s.domain : default_domain(s)).diagonal().norm();
  int count = 0;
  for (const Polygon2& polygon : reconstruction) {
    std::vector<Vec<2>> vertices;
    for (const auto& p : polygon.outer()) vertices.emplace_back(bg::get<0>(p), bg::get<1>(p));
    if (!vertices.empty() && !cut_by_any<2>(vertices, s, tolerance)) ++count;
  }
  return count;
}

int unsupported_components_3(const TriangleMesh& reconstruction, const Sections<3>& s) {
  const double tolerance = 1e-9 * (s.domain ? *s.domain : default_domain(s)).diagonal().norm();
  const int n = int(reconstruction.V.rows());
  std::vector<char> used(n, 0);
  for (int f = 0; f < reconstruction.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = reconstruction.F(f, k);
      if (a < 0 || a >= n) throw InputError("", "reconstruction", "a face index out of range");
      used[a] = 1;
    }
  const std::vector<int> component = vertex_components(reconstruction);
  std::vector<std::vector<Vec<3>>> components(n);
  for (int i = 0; i < n; ++i)
    if (used[i]) components[component[std::size_t(i)]].push_back(reconstruction.V.row(i).transpose());
  int count = 0;
  for (const auto& c : components)
    if (!c.empty() && !cut_by_any<3>(c, s, tolerance)) ++count;
  return count;
}

int count_slivers(const TriangleMesh& m, double degrees) {
  const double cos_limit = std::cos(degrees * M_PI / 180.0);
  int n = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    bool sliver = false;
    for (int c = 0; c < 3; ++c) {
      const Vec<3> a = m.V.row(m.F(f, c)), b = m.V.row(m.F(f, (c + 1) % 3)), d = m.V.row(m.F(f, (c + 2) % 3));
      const Vec<3> u = b - a, w = d - a;
      const double lu = u.norm(), lw = w.norm();
      sliver = sliver || !(lu > 0 && lw > 0) || u.dot(w) / (lu * lw) > cos_limit;
    }
    n += sliver;
  }
  return n;
}


}  // namespace xsr
