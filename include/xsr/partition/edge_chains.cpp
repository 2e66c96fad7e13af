// Arrangement-edge chains for mesh_cell_boundaries: the contours' crossings with the edges of
// the partition, the ids of contour vertices and crossings, and the contour normals.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "xsr/core/planar.h"
#include "xsr/partition/face_mesh_builder.h"

namespace xsr::detail {

template <int D>
Vec<D> Builder<D>::vertex_normal(int s, int c, int j) const {
  if constexpr (D == 2) {
    const Vec<2> d = contour_point(s, c, 1 - j) - contour_point(s, c, j);
    return d.normalized();
  } else {
    const auto& N = contour_edge_normals[flat(s, c)];
    const int n = int(N.size());
    const Vec<3> m = N[(j - 1 + n) % n] + N[j % n];
    return m.norm() > 1e-12 ? Vec<3>(m.normalized()) : N[j % n];
  }
}

template <int D>
int Builder<D>::contour_vertex(int s, int c, int j) {
  if constexpr (D == 3) j %= int(S.sections[s].contours[c].rows());
  auto it = contour_vertex_id.find({s, c, j});
  if (it != contour_vertex_id.end()) return it->second;
  const Vec<D> x = contour_point(s, c, j);
  const double cell = snap > 0 ? snap : 1.0;   // snap 0: only equal points
  std::array<std::int64_t, D> key;
  for (int a = 0; a < D; ++a) key[std::size_t(a)] = std::int64_t(std::clamp(std::floor(x[a] / cell), -4e18, 4e18));
  int id = -1;
  for (int n = 0; n < (D == 2 ? 9 : 27) && id < 0; ++n) {   // the neighbouring cells too
    std::array<std::int64_t, D> k = key;
    for (int a = 0, m = n; a < D; ++a, m /= 3) k[std::size_t(a)] += m % 3 - 1;
    const auto it = contour_point_ids.find({s, k});
    if (it == contour_point_ids.end()) continue;
    for (int other : it->second)
      if ((B.vertices[other] - x).norm() <= snap) id = other;
  }
  if (id < 0) {
    id = add_vertex(x, {P.first_cut + s});
    contour_point_ids[{s, key}].push_back(id);
  }
  mark_contour(id, vertex_normal(s, c, j));
  contour_vertex_id[{s, c, j}] = id;
  return id;
}

template <int D>
void Builder<D>::alias_contour_vertex(int s, int c, int j, int id) {
  if constexpr (D == 3) j %= int(S.sections[s].contours[c].rows());
  if (contour_vertex_id.count({s, c, j})) return;
  contour_vertex_id[{s, c, j}] = id;
  mark_contour(id, vertex_normal(s, c, j));
}

template <int D>
PlaneFrame Builder<D>::frame_of(int plane) const {
  PlaneFrame f;
  if constexpr (D == 3) {
    f.n = P.hyperplanes[plane].normal();
    f.o = -P.hyperplanes[plane].offset() * f.n;
    plane_frame(f.n, f.u, f.v);
  }
  return f;
}

template <int D>
double Builder<D>::segment_length(const Hit& h) const {
  return (contour_point(h.s, h.c, h.k + 1) - contour_point(h.s, h.c, h.k)).norm();
}

template <int D>
void Builder<D>::report_disagreements(const std::vector<Hit>& hits, double len) {
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    std::map<int, std::size_t> nearest;   // other section -> its nearest crossing
    for (std::size_t j = 0; j < hits.size(); ++j) {
      if (hits[j].s == hits[i].s) continue;
      auto it = nearest.find(hits[j].s);
      if (it == nearest.end() || std::abs(hits[j].se - hits[i].se) < std::abs(hits[it->second].se - hits[i].se))
        nearest[hits[j].s] = j;
    }
    for (auto [sec, j] : nearest) pairs.insert({std::min(i, j), std::max(i, j)});
  }
  for (auto [i, j] : pairs) {
    const double gap = std::abs(hits[i].se - hits[j].se) * len;
    // Two polygons approximating one smooth shape cross a line at chord points up to a
    // sagitta (about segment² / 8R) apart: only gaps beyond a tenth of the longer segment count.
    const double chord = std::max(segment_length(hits[i]), segment_length(hits[j]));
    if (gap <= std::max(snap, 0.1 * chord) || gap > max_gap) continue;
    ++disagree_places;
    if (gap > disagree_gap) {
      disagree_gap = gap;
      disagree_sections = {std::min(hits[i].s, hits[j].s), std::max(hits[i].s, hits[j].s)};
    }
  }
}

template <int D>
void Builder<D>::build_chain(int a, int b) {
  const std::uint64_t key = edge_key(a, b);
  if (chains.count(key)) return;
  if (a > b) std::swap(a, b);
  const Vec<D> xa = P.vertices[a], xb = P.vertices[b];
  const double len = (xb - xa).norm();
  const std::vector<int> L = common_planes(P.vertex_planes[a], P.vertex_planes[b]);
  std::vector<std::pair<double, int>> split = {{0.0, a}, {1.0, b}};
  std::vector<Hit> hits;
  for (int p : L) {
    if (!P.is_cut(p)) continue;
    const int s = p - P.first_cut;
    const auto& sec = S.sections[s];
    for (int c = 0; c < int(sec.contours.size()); ++c) {
      if constexpr (D == 2) {
        for (int j = 0; j < 2; ++j) {
          const Vec<2> q = contour_point(s, c, j);
          const double t = (q - xa).dot(xb - xa) / (len * len);
          if (t * len < -snap || (1 - t) * len < -snap) continue;
          if (std::abs(t) * len <= snap) alias_contour_vertex(s, c, j, a);
          else if (std::abs(1 - t) * len <= snap) alias_contour_vertex(s, c, j, b);
          else split.push_back({t, contour_vertex(s, c, j)});
        }
      } else {
        const PlaneFrame F = frame_of(p);
        const Vec<2> a2 = F(xa), b2 = F(xb), e = b2 - a2;
        // A hit lies within snap of the edge and of a contour segment (a vertex on the edge:
        // within snap of its line, and of its ends along it).
        Eigen::AlignedBox<double, 2> reach(a2.cwiseMin(b2), a2.cwiseMax(b2));
        const double m = 3 * snap + 1e-12 * len;
        reach.min().array() -= m;
        reach.max().array() += m;
        if (!reach.intersects(contour_frame_box[std::size_t(flat(s, c))])) continue;
        const int n = int(sec.contours[c].rows());
        for (int k = 0; k < n; ++k) {
          const Vec<2> p0 = F(contour_point(s, c, k)), p1 = F(contour_point(s, c, k + 1)), g = p1 - p0;
          const double lk = g.norm();
          const double denom = cross2(e, g);
          if (std::abs(denom) <= 1e-14 * len * lk) {   // parallel: a contour vertex may lie on the edge
            const double se = (p0 - a2).dot(e) / (len * len);
            const bool on_line = std::abs(cross2(e, p0 - a2)) / len <= snap;
            if (on_line && se * len >= -snap && (1 - se) * len >= -snap) hits.push_back({se, 0.0, s, c, k, true});
            continue;
          }
          const double se = cross2(p0 - a2, g) / denom;       // along the edge
          const double tk = cross2(p0 - a2, e) / denom;       // along the contour segment
          if (se * len < -snap || (1 - se) * len < -snap) continue;
          if (tk * lk < -snap || (1 - tk) * lk <= snap) continue;   // the next segment's start
          hits.push_back({se, tk, s, c, k, std::abs(tk) * lk <= snap});
        }
      }
    }
  }
  if constexpr (D == 3) {
    report_disagreements(hits, len);
    // Hits closer than `snap` along the edge are one point: where the contours of the two
    // planes through the edge meet their common line (consistent sections always do), or a
    // contour vertex lying on the edge.
    std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.se < y.se; });
    for (std::size_t i = 0; i < hits.size();) {
      std::size_t j = i;
      while (j + 1 < hits.size() && (hits[j + 1].se - hits[j].se) * len <= snap) ++j;
      const double se = hits[i].se;
      const bool at_a = std::abs(se) * len <= snap, at_b = std::abs(1 - se) * len <= snap;
      int id = at_a ? a : (at_b ? b : -1);
      for (std::size_t m = i; m <= j && id < 0; ++m)
        if (hits[m].at_vertex) id = contour_vertex(hits[m].s, hits[m].c, hits[m].k);
      if (id < 0) id = add_vertex(xa + se * (xb - xa), L);
      for (int q : L) add_plane(B.planes[id], q);
      for (std::size_t m = i; m <= j; ++m) {
        const Hit& h = hits[m];
        if (h.at_vertex) {
          alias_contour_vertex(h.s, h.c, h.k, id);
        } else {
          mark_contour(id, contour_edge_normals[flat(h.s, h.c)][h.k]);
          crossings[{h.s, h.c, h.k}].push_back({h.tk, id});
        }
      }
      if (!at_a && !at_b) split.push_back({se, id});
      i = j + 1;
    }
  }
  std::sort(split.begin(), split.end());
  std::vector<int> chain;
  for (std::size_t i = 0; i < split.size(); ++i) {
    if (!chain.empty() && chain.back() == split[i].second) continue;
    if (!chain.empty()) {
      const double t0 = split[i - 1].first, t1 = split[i].first;
      // 2D: a piece between two interval ends gets a vertex inside even when it is shorter
      // than h, so that a short interval's inside has a positive value (without it the field
      // would be 0 along the whole interval and the interval would have no inside).
      const bool between_ends = D == 2 && B.on_contour[std::size_t(split[i - 1].second)] &&
                                B.on_contour[std::size_t(split[i].second)];
      const int pieces = std::max(between_ends ? 2 : 1, int(std::ceil((t1 - t0) * len / h - 1e-9)));
      for (int q = 1; q < pieces; ++q)
        chain.push_back(add_vertex(xa + (t0 + (t1 - t0) * q / pieces) * (xb - xa), L));
    }
    chain.push_back(split[i].second);
  }
  chains[key] = chain;
}

template struct Builder<2>;
template struct Builder<3>;

void contour_normals(Builder<3>& bld) {
  for (const auto& sec : bld.S.sections)
    for (auto& N : inward_edge_normals(sec.contours, sec.normal.normalized())) bld.contour_edge_normals.push_back(std::move(N));
}

void contour_frame_boxes(Builder<3>& bld) {
  for (int s = 0; s < int(bld.S.sections.size()); ++s) {
    const PlaneFrame F = bld.frame_of(bld.P.first_cut + s);
    for (int c = 0; c < int(bld.S.sections[s].contours.size()); ++c) {
      Eigen::AlignedBox<double, 2> box;
      for (int k = 0; k < int(bld.S.sections[s].contours[c].rows()); ++k) box.extend(F(bld.contour_point(s, c, k)));
      bld.contour_frame_box.push_back(box);
    }
  }
}

}  // namespace xsr::detail
