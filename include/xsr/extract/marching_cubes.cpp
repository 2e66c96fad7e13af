#include "xsr/extract/marching_cubes.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>
#include "xsr/core/error.h"
#include "xsr/core/vertex_normals.h"
#include "xsr/extract/marching_squares.h"
#include "xsr/options.h"

namespace xsr {
namespace {

using Vec3 = Vec<3>;
using Key = std::int64_t;  // >= 0: a grid edge (vertex welded by edge id); < 0: a polygon centre

// Cube-local topology, derived from the cube's symmetry instead of typed in.
//  corner c = x + 2y + 4z (offsets 0/1);
//  edge e = 4·axis + bu + 2·bw, with u = axis+1, w = axis+2 (mod 3) the offsets of its lower end;
//  face f = 2·axis + side; its corners in the "canonical" order (u,w) = (0,0),(1,0),(1,1),(0,1),
//  counter-clockwise about +axis, which is the inward normal for side 0 and the outward one
//  for side 1.
struct CubeTopology {
  int edge_lower[12][3];   // offsets of the edge's lower corner
  int edge_faces[12][2];   // the two faces that contain the edge
  int face_corner[6][4];   // canonical corner order
  int face_edge[6][4];     // square side k (corner k -> k+1) as a cube edge

  static int edge_id(const int lower[3], int axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    return 4 * axis + lower[u] + 2 * lower[w];
  }
  CubeTopology() {
    for (int e = 0; e < 12; ++e) {
      const int a = e / 4, u = (a + 1) % 3, w = (a + 2) % 3;
      edge_lower[e][a] = 0;
      edge_lower[e][u] = e & 1;
      edge_lower[e][w] = (e >> 1) & 1;
      edge_faces[e][0] = 2 * u + edge_lower[e][u];
      edge_faces[e][1] = 2 * w + edge_lower[e][w];
    }
    const int cu[4] = {0, 1, 1, 0}, cw[4] = {0, 0, 1, 1};
    for (int f = 0; f < 6; ++f) {
      const int a = f / 2, side = f % 2, u = (a + 1) % 3, w = (a + 2) % 3;
      for (int k = 0; k < 4; ++k) {
        int o[3];
        o[a] = side;
        o[u] = cu[k];
        o[w] = cw[k];
        face_corner[f][k] = o[0] + 2 * o[1] + 4 * o[2];
      }
      // Sides 0 and 2 run along u, 1 and 3 along w; name each by its lower corner.
      for (int k = 0; k < 4; ++k) {
        const int k1 = (k + 1) % 4;
        int lo[3];
        lo[a] = side;
        lo[u] = std::min(cu[k], cu[k1]);
        lo[w] = std::min(cw[k], cw[k1]);
        face_edge[f][k] = edge_id(lo, k % 2 == 0 ? u : w);
      }
    }
  }
  bool share_face(int e0, int e1) const {
    for (int a : edge_faces[e0])
      for (int b : edge_faces[e1])
        if (a == b) return true;
    return false;
  }
};

const CubeTopology& topology() {
  static const CubeTopology t;
  return t;
}

struct Samples {
  const Grid<3>& g;
  double iso;
  int n[3];

  explicit Samples(const Grid<3>& grid, double level) : g(grid), iso(level) {
    for (int a = 0; a < 3; ++a) n[a] = g.size[a];
    find_groups();
  }
  bool in_grid(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2]; }
  double value(int i, int j, int k) const { return mc_sample(g, i, j, k); }
  // Cubes are grouped by q = (c + 1) / 8 per axis (c from -1, the padding): the corners of
  // group q lie in the point blocks q - 1 and q. A group may be crossed only if one of those
  // blocks is stored, or they (and the padding beyond the grid) hold both signs; every other
  // cube has corners of one side only and is skipped.
  int groups[3];
  std::vector<char> cross, row_cross;   // per group; per (qj, qk) row
  void find_groups() {
    const Eigen::Vector3i nb = g.blocks();
    for (int a = 0; a < 3; ++a) groups[a] = n[a] / Grid<3>::block_side + 1;
    cross.assign(std::size_t(groups[0]) * groups[1] * groups[2], 0);
    row_cross.assign(std::size_t(groups[1]) * groups[2], 0);
    for (int qk = 0; qk < groups[2]; ++qk)
      for (int qj = 0; qj < groups[1]; ++qj)
        for (int qi = 0; qi < groups[0]; ++qi) {
          const int q[3] = {qi, qj, qk};
          int signs = 0;
          bool stored = false;
          for (int a = 0; a < 3; ++a)
            if (8 * q[a] - 1 < 0 || 8 * q[a] + 7 > n[a] - 1) signs |= 2;   // the padding: outside
          for (int c = 0; c < 8 && !stored; ++c) {
            const int b[3] = {qi - 1 + (c & 1), qj - 1 + ((c >> 1) & 1), qk - 1 + (c >> 2)};
            if (b[0] < 0 || b[1] < 0 || b[2] < 0 || b[0] >= nb[0] || b[1] >= nb[1] || b[2] >= nb[2]) continue;
            const std::size_t id = (std::size_t(b[2]) * nb[1] + b[1]) * nb[0] + b[0];
            stored = g.slot[id] >= 0;
            signs |= g.sign[id] > 0 ? 1 : 2;
          }
          if (stored || signs == 3) {
            cross[(std::size_t(qk) * groups[1] + qj) * groups[0] + qi] = 1;
            row_cross[std::size_t(qk) * groups[1] + qj] = 1;
          }
        }
  }

  Key key(const int s[3], int axis) const { return mc_edge_key(g, s[0], s[1], s[2], axis); }

  // grad f at a sample: central differences, one-sided at the border and beside samples that
  // hold only their side (±inf, sparse sampling).
  Vec3 gradient(const int s[3]) const {
    Vec3 d = Vec3::Zero();
    const double here = value(s[0], s[1], s[2]);
    for (int a = 0; a < 3; ++a) {
      if (n[a] < 2) continue;
      int lo[3] = {s[0], s[1], s[2]}, hi[3] = {s[0], s[1], s[2]};
      lo[a] = std::max(s[a] - 1, 0);
      hi[a] = std::min(s[a] + 1, n[a] - 1);
      double vl = value(lo[0], lo[1], lo[2]), vh = value(hi[0], hi[1], hi[2]);
      if (!std::isfinite(vl)) { vl = here; lo[a] = s[a]; }
      if (!std::isfinite(vh)) { vh = here; hi[a] = s[a]; }
      if (hi[a] > lo[a]) d[a] = (vh - vl) / (g.spacing * (hi[a] - lo[a]));
    }
    return d;
  }

  // Position and unit normal of the crossing on grid edge `k`.
  void vertex(Key k, Vec3& p, Vec3& normal) const {
    double t;
    p = mc_edge_point(g, k, iso, &t);
    int a[3], axis;
    mc_edge_of_key(g, k, a, axis);
    int b[3] = {a[0], a[1], a[2]};
    ++b[axis];
    const double va = value(a[0], a[1], a[2]);
    // Towards the outside sample: the fallback, and the normal of the border cap.
    Vec3 along = Vec3::Zero();
    along[axis] = va >= iso ? 1.0 : -1.0;
    if (!in_grid(a[0], a[1], a[2]) || !in_grid(b[0], b[1], b[2])) {
      normal = along;
      return;
    }
    const Vec3 grad = (1.0 - t) * gradient(a) + t * gradient(b);
    const double len = grad.norm();
    normal = (len > 0 && std::isfinite(len)) ? Vec3(-grad / len) : along;
  }
};

struct Slab {
  std::vector<std::array<Key, 3>> triangles;
  std::vector<Vec3> centre_position, centre_normal;
};

// All cubes whose lower corner has z in [k0, k1) (padded range starts at -1).
void march_slab(const Samples& fd, const std::vector<Key>& skip, int k0, int k1, Slab& out) {
  const CubeTopology& T = topology();
  const double iso = fd.iso;
  constexpr int B = Grid<3>::block_side;
  for (int k = k0; k < k1; ++k)
    for (int j = -1; j < fd.n[1]; ++j) {
      const std::size_t row = std::size_t((k + 1) / B) * fd.groups[1] + (j + 1) / B;
      if (!fd.row_cross[row]) continue;
      for (int i = -1; i < fd.n[0]; ++i) {
        if (!fd.cross[row * fd.groups[0] + (i + 1) / B]) {
          i += B - 1 - (i + 1) % B;   // to the group's last cube
          continue;
        }
        double v[8];
        bool in[8];
        int count = 0;
        for (int c = 0; c < 8; ++c) {
          v[c] = fd.value(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
          in[c] = v[c] >= iso;
          count += in[c];
        }
        if (count == 0 || count == 8) continue;
        if (!skip.empty() && std::binary_search(skip.begin(), skip.end(), mc_cube_id(fd.g, i, j, k))) continue;

        // Oriented segments of the six faces, inside on the left seen from inside the cube,
        // so the cube beside each face traverses the same segments backwards.
        int next[12];
        std::fill(next, next + 12, -1);
        for (int f = 0; f < 6; ++f) {
          const int* fc = T.face_corner[f];
          const bool fin[4] = {in[fc[0]], in[fc[1]], in[fc[2]], in[fc[3]]};
          // Canonical corner order in both cubes: the same sum, the same decision.
          const bool join = ((v[fc[0]] + v[fc[1]]) + (v[fc[2]] + v[fc[3]])) * 0.25 >= iso;
          int seg[2][2];
          const int ns = square_segments(fin, join, seg);
          for (int s = 0; s < ns; ++s) {
            int from = T.face_edge[f][seg[s][0]], to = T.face_edge[f][seg[s][1]];
            if (f % 2 == 1) std::swap(from, to);  // canonical order is clockwise seen from inside
            if (next[from] != -1) throw std::logic_error("marching_cubes: two segments leave one crossing");
            next[from] = to;
          }
        }

        auto edge_key = [&](int e) {
          const int s[3] = {i + T.edge_lower[e][0], j + T.edge_lower[e][1], k + T.edge_lower[e][2]};
          return fd.key(s, e / 4);
        };
        bool done[12] = {};
        for (int e0 = 0; e0 < 12; ++e0) {
          if (next[e0] < 0 || done[e0]) continue;
          int poly[12], m = 0;
          for (int e = e0; !done[e];) {
            if (next[e] < 0 || m == 12) throw std::logic_error("marching_cubes: open polygon in a cube");
            done[e] = true;
            poly[m++] = e;
            e = next[e];
            if (e != e0 && done[e]) throw std::logic_error("marching_cubes: polygon does not close");
          }
          Key key[12];
          for (int a = 0; a < m; ++a) key[a] = edge_key(poly[a]);
          if (m == 3) {
            out.triangles.push_back({key[0], key[1], key[2]});
            continue;
          }
          Vec3 p[12], nrm[12];
          for (int a = 0; a < m; ++a) fd.vertex(key[a], p[a], nrm[a]);
          if (m == 4) {
            // A diagonal between crossings on a common face could also be drawn by the cube
            // across that face; one through the cube's interior belongs to this cube alone.
            // (For a 4-gon both diagonals are interior: a shared face would put two of its
            // vertices on one cube edge. The test is a guard.)
            const bool d02 = !T.share_face(poly[0], poly[2]), d13 = !T.share_face(poly[1], poly[3]);
            if (d02 || d13) {
              const bool use02 = d02 && (!d13 || (p[0] - p[2]).squaredNorm() <= (p[1] - p[3]).squaredNorm());
              if (use02) {
                out.triangles.push_back({key[0], key[1], key[2]});
                out.triangles.push_back({key[0], key[2], key[3]});
              } else {
                out.triangles.push_back({key[1], key[2], key[3]});
                out.triangles.push_back({key[1], key[3], key[0]});
              }
              continue;
            }
          }
          // Fan around a new vertex at the vertex mean.
          Vec3 c = Vec3::Zero(), cn = Vec3::Zero(), area = Vec3::Zero();
          for (int a = 0; a < m; ++a) {
            c += p[a];
            cn += nrm[a];
          }
          c /= double(m);
          for (int a = 0; a < m; ++a) area += (p[a] - c).cross(p[(a + 1) % m] - c);
          if (!(cn.norm() > 1e-12)) cn = area;   // opposite normals cancelled: use the polygon's
          if (!(cn.norm() > 0)) cn = nrm[0];
          const Key centre = -Key(out.centre_position.size()) - 1;
          out.centre_position.push_back(c);
          out.centre_normal.push_back(cn.normalized());
          for (int a = 0; a < m; ++a) out.triangles.push_back({centre, key[a], key[(a + 1) % m]});
        }
      }
    }
}

}  // namespace

double mc_sample(const Grid<3>& g, int i, int j, int k) {
  const bool in = i >= 0 && j >= 0 && k >= 0 && i < g.size[0] && j < g.size[1] && k < g.size[2];
  return in ? g.value(Eigen::Vector3i(i, j, k)) : -std::numeric_limits<double>::infinity();
}

std::int64_t mc_cube_id(const Grid<3>& g, int i, int j, int k) {
  return ((Key(k) + 1) * (g.size[1] + 1) + (j + 1)) * (g.size[0] + 1) + (i + 1);
}

std::int64_t mc_edge_key(const Grid<3>& g, int i, int j, int k, int axis) {
  return (((Key(k) + 1) * (g.size[1] + 2) + (j + 1)) * (g.size[0] + 2) + (i + 1)) * 3 + axis;
}

void mc_edge_of_key(const Grid<3>& g, std::int64_t key, int lower[3], int& axis) {
  const Key px = g.size[0] + 2, py = g.size[1] + 2;
  axis = int(key % 3);
  Key r = key / 3;
  lower[0] = int(r % px) - 1;
  r /= px;
  lower[1] = int(r % py) - 1;
  lower[2] = int(r / py) - 1;
}

Vec<3> mc_edge_point(const Grid<3>& g, std::int64_t key, double iso, double* t_out) {
  int a[3], axis;
  mc_edge_of_key(g, key, a, axis);
  int b[3] = {a[0], a[1], a[2]};
  ++b[axis];
  const double t = crossing_parameter(mc_sample(g, a[0], a[1], a[2]), mc_sample(g, b[0], b[1], b[2]), iso);
  if (t_out) *t_out = t;
  Vec<3> p;
  for (int c = 0; c < 3; ++c) p[c] = g.origin[c] + g.spacing * (double(a[c]) + (c == axis ? t : 0.0));
  return p;
}

TriangleMesh marching_cubes(const Grid<3>& g, double iso, int threads) { return marching_cubes(g, iso, CubePatch{}, threads); }

TriangleMesh marching_cubes(const Grid<3>& g, double iso, const CubePatch& patch, int requested_threads) {
  for (int a = 0; a < 3; ++a)
    if (g.size[a] < 1) throw InputError("", "grid", "size along axis " + std::to_string(a) + " is " + std::to_string(g.size[a]));
  if (!g.valid()) throw InputError("", "grid", "its block tables do not match its size (call clear or store_all)");
  topology();  // build the static table before the threads start
  const Samples fd(g, iso);

  // z-slabs of cube layers -1 .. nz-1; results are merged in slab order, so the output is the
  // same for any thread count.
  const int layers = fd.n[2] + 1;
  const std::int64_t cubes = std::int64_t(fd.n[0] + 1) * (fd.n[1] + 1) * layers;
  const int threads = std::min({thread_count(requested_threads), layers, cubes < 32768 ? 1 : 64});
  std::vector<Slab> slabs(threads);
  std::vector<std::exception_ptr> errors(threads);
  auto run = [&](int t) {
    try {
      march_slab(fd, patch.cubes, -1 + int(std::int64_t(layers) * t / threads), -1 + int(std::int64_t(layers) * (t + 1) / threads), slabs[t]);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  if (threads == 1) {
    run(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(run, t);
    for (auto& th : pool) th.join();
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);

  // Weld: one vertex per crossed grid edge, numbered in edge-id order; then the centres.
  std::vector<Key> keys;
  std::size_t nf = patch.triangles.size(), nc = 0;
  const Key first_patch = patch_key(0);
  for (const Slab& s : slabs) {
    nf += s.triangles.size();
    nc += s.centre_position.size();
    for (const auto& tri : s.triangles)
      for (Key k : tri)
        if (k >= 0) keys.push_back(k);
  }
  for (const auto& tri : patch.triangles)
    for (Key k : tri)
      if (k >= 0 && k < first_patch) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  TriangleMesh mesh;
  mesh.V.resize(Eigen::Index(keys.size() + nc + patch.vertices.size()), 3);
  mesh.N.resize(mesh.V.rows(), 3);
  mesh.F.resize(Eigen::Index(nf), 3);
  for (std::size_t a = 0; a < keys.size(); ++a) {
    Vec3 p, n;
    fd.vertex(keys[a], p, n);
    mesh.V.row(Eigen::Index(a)) = p.transpose();
    mesh.N.row(Eigen::Index(a)) = n.transpose();
  }
  Eigen::Index row = 0, centre_base = Eigen::Index(keys.size());
  for (const Slab& s : slabs) {
    for (std::size_t c = 0; c < s.centre_position.size(); ++c) {
      mesh.V.row(centre_base + Eigen::Index(c)) = s.centre_position[c].transpose();
      mesh.N.row(centre_base + Eigen::Index(c)) = s.centre_normal[c].transpose();
    }
    for (const auto& tri : s.triangles) {
      for (int c = 0; c < 3; ++c)
        mesh.F(row, c) = tri[c] >= 0 ? int(std::lower_bound(keys.begin(), keys.end(), tri[c]) - keys.begin())
                                     : int(centre_base + (-tri[c] - 1));
      ++row;
    }
    centre_base += Eigen::Index(s.centre_position.size());
  }
  // The patch: its vertices after the centres, normals from its triangles' areas.
  const Eigen::Index patch_base = centre_base;
  for (std::size_t v = 0; v < patch.vertices.size(); ++v) mesh.V.row(patch_base + Eigen::Index(v)) = patch.vertices[v].transpose();
  for (const auto& tri : patch.triangles) {
    for (int c = 0; c < 3; ++c) {
      if (tri[c] >= first_patch) {
        if (tri[c] - first_patch >= Key(patch.vertices.size())) throw std::logic_error("marching_cubes: patch vertex out of range");
        mesh.F(row, c) = int(patch_base + (tri[c] - first_patch));
      } else {
        mesh.F(row, c) = int(std::lower_bound(keys.begin(), keys.end(), tri[c]) - keys.begin());
      }
    }
    ++row;
  }
  area_weighted_normals(mesh, patch_base);
  return mesh;
}

}  // namespace xsr
