#include "xsr/interpolate/cell_tables_3.h"

#include <algorithm>
#include <array>
#include <cmath>

// The passes over arrays are compiled twice on x86-64 with GCC, for AVX2 and for the
// baseline, and the loader picks the one the processor runs (the build stays portable;
// XSR_NO_TARGET_CLONES: the baseline only).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(XSR_NO_TARGET_CLONES)
#define XSR_VECTORISE __attribute__((target_clones("avx2", "default")))
#else
#define XSR_VECTORISE
#endif

namespace xsr {
namespace element {
#include "xsr/interpolate/mvc_element4.h"
}  // namespace element

namespace {

using element::xsr_any4;
using element::xsr_d4;
using element::XSR_D4;
using element::xsr_m4;
using element::xsr_select4;

// Four points at a time: every per-element value below is a Lanes4, one lane per point, so a
// pass loads an element's data once for the four and the SIMD lanes are the points.

// Each triangle's tier (xsr_far_tier: 1 midpoint rule, 2 seven-point rule, 0 exact) and, for
// tier 1, T = h A / 3 (xsr_far_midpoint's c); 0 otherwise.
XSR_VECTORISE void tier_pass(const CellTables3& t, const xsr_d4* X, double theta, xsr_d4* __restrict T,
                             xsr_d4* __restrict tier) {
  for (int f = 0; f < t.nf; ++f) {
    const std::size_t k = std::size_t(f);
    xsr_m4 within;
    const xsr_m4 mid = element::xsr_far_tier4(t.cx[k] - X[0], t.cy[k] - X[1], t.cz[k] - X[2], t.d2[k], theta, &within);
    const xsr_d4 one = xsr_select4(XSR_D4(0.0), XSR_D4(1.0), mid), two = xsr_select4(XSR_D4(0.0), XSR_D4(1.0), within);
    tier[f] = one + 2.0 * (two - one);
    T[f] = one * (t.av[k] - (t.ax[k] * X[0] + t.ay[k] * X[1] + t.az[k] * X[2]));
  }
}

// The midpoint rule gives vertex i of triangle f the weight T_f (K_a + K_b), a and b its two
// edges at i, K_e = 1 / |m_e - x|^4. Summed over i's triangles, each edge e at i appears once
// per triangle on it: w_i = sum over i's edges of Q_e, Q_e = K_e (T_f1 + T_f2) (f1, f2: e's
// two triangles; #F stands for none, T[#F] = 0). The floor keeps Q finite for an edge through
// x, whose triangles are never far (T = 0).
XSR_VECTORISE void edge_pass(const CellTables3& t, const xsr_d4* X, const xsr_d4* __restrict T,
                             xsr_d4* __restrict Q) {
  for (int e = 0; e < t.ne; ++e) {
    const std::size_t k = std::size_t(e);
    const xsr_d4 dx = t.mx[k] - X[0], dy = t.my[k] - X[1], dz = t.mz[k] - X[2];
    const xsr_d4 m2 = dx * dx + dy * dy + dz * dz, m4 = m2 * m2;
    Q[e] = (T[t.f1[k]] + T[t.f2[k]]) / xsr_select4(XSR_D4(1e-280), m4, m4 > 1e-280);
  }
  for (const auto& [e, f] : t.extra) {   // triangles beyond two per edge
    const std::size_t k = std::size_t(e);
    const xsr_d4 dx = t.mx[k] - X[0], dy = t.my[k] - X[1], dz = t.mz[k] - X[2];
    const xsr_d4 m2 = dx * dx + dy * dy + dz * dz, m4 = m2 * m2;
    Q[e] += T[f] / xsr_select4(m4, XSR_D4(1e-280), m4 < 1e-280);
  }
}

// lambda_i = the sum of Q over vertex i's edges.
XSR_VECTORISE void gather_pass(const CellTables3& t, const xsr_d4* __restrict Q, xsr_d4* __restrict lambda) {
  for (int i = 0; i < t.nv; ++i) {
    xsr_d4 acc = XSR_D4(0.0);
    for (int k = t.vertex_start[std::size_t(i)]; k < t.vertex_start[std::size_t(i) + 1]; ++k)
      acc += Q[t.vertex_edges[std::size_t(k)]];
    lambda[i] = acc;
  }
}

// The nearer triangles (list[0 .. n)): the 7-point rule and the exact formula as
// mvc_element4.h's four-lane forms, added to lambda. tier: the triangles' tiers, or null for
// "every triangle exact". A lane whose point is on a vertex or inside a triangle takes the scalar
// formula, and from then on nothing more (its coordinates are that triangle's).
XSR_VECTORISE void near_pass(const CellBoundary<3>& c, const int* __restrict list, int n, const xsr_d4* __restrict tier,
                             const xsr_d4* X, double eps, xsr_d4* __restrict lambda) {
  const int nv = int(c.V.rows());
  xsr_m4 done = XSR_D4(0.0) != XSR_D4(0.0);
  for (int k = 0; k < n; ++k) {
    const int f = list[k];
    xsr_m4 rule7 = done & ~done, exact = ~done;   // every triangle exact without tiers
    if (tier) {
      rule7 = ~done & (tier[f] == 2.0);
      exact = ~done & (tier[f] == 0.0);
    }
    if (!xsr_any4(rule7 | exact)) continue;
    const int v[3] = {c.F(f, 0), c.F(f, 1), c.F(f, 2)};
    xsr_d4 s[9], sum[3];
    for (int j = 0; j < 3; ++j)
      for (int a = 0; a < 3; ++a) s[3 * j + a] = c.V(v[j], a) - X[a];
    const xsr_m4 special = element::xsr_near_triangle4(s, rule7, exact, eps, sum);
    for (int l = 0; l < 4; ++l)
      if (special[l]) {
        double sl[9], wl[3];
        for (int q = 0; q < 9; ++q) sl[q] = s[q][l];
        const int status = element::xsr_mvc_triangle(sl, wl, eps);
        if (status == XSR_ON_ELEMENT) {
          for (int i = 0; i < nv; ++i) lambda[i][l] = 0.0;
          done[l] = -1;
        }
        if (status != XSR_SKIP)
          for (int j = 0; j < 3; ++j) lambda[v[j]][l] += wl[j];
      }
    for (int j = 0; j < 3; ++j) lambda[v[j]] += sum[j];
  }
}

// F from the weights: lambda_i / sum, G(lambda) (xsr_hermite_lift4), h = f_i + g_i . (x - v_i),
// then the Hermite sum, each lane in the vertices' order (a vertex and its corner copies as one,
// CellBoundary::copy_start). NaN where a point has no coordinates.
XSR_VECTORISE void lift_pass(const CellBoundary<3>& c, const CellTables3& t, const xsr_d4* X,
                             const xsr_d4* __restrict lambda, bool linear, double* out) {
  xsr_d4 sum = XSR_D4(0.0), lin = XSR_D4(0.0), num = XSR_D4(0.0), den = XSR_D4(0.0);
  for (int i = 0; i < t.nv; ++i) sum += lambda[i];
  auto h = [&](int i) {
    const std::size_t k = std::size_t(i);
    return c.f[i] + (t.gx[k] * (X[0] - t.vx[k]) + t.gy[k] * (X[1] - t.vy[k]) + t.gz[k] * (X[2] - t.vz[k]));
  };
  const int n0 = primary_rows<3>(c);
  for (int i = 0; i < n0; ++i) {
    const int k0 = c.copy_start.empty() ? 0 : c.copy_start[std::size_t(i)];
    const int k1 = c.copy_start.empty() ? 0 : c.copy_start[std::size_t(i) + 1];
    if (k0 == k1) {   // no copies
      const xsr_d4 l = lambda[i] / sum;
      lin += l * c.f[i];
      if (linear) continue;
      const xsr_d4 mu = element::xsr_hermite_lift4(l);
      num += mu * h(i);
      den += mu;
      continue;
    }
    // A vertex with corner copies: their coordinates summed, their terms weighted by them.
    xsr_d4 w = lambda[i], wh = lambda[i] * h(i);
    for (int k = k0; k < k1; ++k) {
      w += lambda[k];
      wh += lambda[k] * h(k);
    }
    const xsr_d4 l = w / sum;
    lin += l * c.f[i];
    if (linear) continue;
    const xsr_d4 mu = element::xsr_hermite_lift4(l);
    num += mu * (wh / xsr_select4(w, XSR_D4(1.0), w == 0.0));
    den += mu;
  }
  for (int q = 0; q < 4; ++q)
    out[q] = !(std::fabs(sum[q]) > 0.0) || !std::isfinite(sum[q]) ? std::nan("")
             : linear || !(den[q] > 0.0)                           ? lin[q]
                                                                   : num[q] / den[q];
}

}  // namespace

CellTables3 cell_tables_3(const CellBoundary<3>& c) {
  CellTables3 t;
  t.nv = int(c.V.rows());
  t.nf = int(c.F.rows());
  // The edges: each triangle side (key: its two vertices, lower first) with its triangle and
  // position (3 f + j), sorted once; equal keys are one edge, numbered in the keys' order.
  std::vector<std::pair<std::int64_t, int>> sides(std::size_t(3 * t.nf));
  for (int f = 0; f < t.nf; ++f)
    for (int j = 0; j < 3; ++j) {
      const std::int64_t a = c.F(f, j), b = c.F(f, (j + 1) % 3);
      sides[std::size_t(3 * f + j)] = {std::min(a, b) * t.nv + std::max(a, b), 3 * f + j};
    }
  std::sort(sides.begin(), sides.end());
  t.f1.reserve(sides.size() / 2 + 1);
  t.f2.reserve(sides.size() / 2 + 1);
  std::vector<int> degree(std::size_t(t.nv) + 1, 0);
  std::vector<std::array<int, 2>> ends;   // each edge's two vertices
  for (std::size_t k = 0; k < sides.size(); ++k) {
    const int f = sides[k].second / 3;
    if (k == 0 || sides[k].first != sides[k - 1].first) {   // a new edge
      const int a = int(sides[k].first / t.nv), b = int(sides[k].first % t.nv);
      ends.push_back({a, b});
      t.mx.push_back((c.V(a, 0) + c.V(b, 0)) / 2.0);   // as far_record: (a + b) / 2
      t.my.push_back((c.V(a, 1) + c.V(b, 1)) / 2.0);
      t.mz.push_back((c.V(a, 2) + c.V(b, 2)) / 2.0);
      // Each edge's two triangles (an edge with one has the pad triangle #F, whose T is 0; the
      // boundaries are closed, so more than two is not expected and goes to `extra`).
      t.f1.push_back(f);
      t.f2.push_back(t.nf);
      ++degree[std::size_t(a) + 1];
      ++degree[std::size_t(b) + 1];
    } else if (t.f2.back() == t.nf) {
      t.f2.back() = f;
    } else {
      t.extra.push_back({int(t.f1.size()) - 1, f});
    }
  }
  t.ne = int(t.f1.size());
  // Each vertex's edges, in the edges' order.
  for (int i = 0; i < t.nv; ++i) degree[std::size_t(i) + 1] += degree[std::size_t(i)];
  t.vertex_start = degree;
  t.vertex_edges.resize(std::size_t(degree[std::size_t(t.nv)]));
  for (int e = 0; e < t.ne; ++e)
    for (const int i : ends[std::size_t(e)]) t.vertex_edges[std::size_t(degree[std::size_t(i)]++)] = e;
  if (c.far.size() == std::size_t(t.nf) * XSR_FAR_RECORD)
    for (int f = 0; f < t.nf; ++f) {
      const double* r = c.far.data() + std::size_t(f) * XSR_FAR_RECORD;
      t.cx.push_back(r[0]); t.cy.push_back(r[1]); t.cz.push_back(r[2]); t.d2.push_back(r[3]);
      t.ax.push_back(r[13]); t.ay.push_back(r[14]); t.az.push_back(r[15]); t.av.push_back(r[16]);
    }
  for (int i = 0; i < t.nv; ++i) {
    t.vx.push_back(c.V(i, 0)); t.vy.push_back(c.V(i, 1)); t.vz.push_back(c.V(i, 2));
    t.gx.push_back(c.G(i, 0)); t.gy.push_back(c.G(i, 1)); t.gz.push_back(c.G(i, 2));
  }
  return t;
}

void hermite_mvc_3x4(const CellBoundary<3>& c, const CellTables3& t, const Vec<3>* x, Interpolation how, double eps,
                     double far_field, Scratch3& s, double* out) {
  const int nv = t.nv, nf = t.nf, ne = t.ne;
  if (s.tables != &t) {
    s.tables = &t;
    s.T.assign(std::size_t(nf) + 1, Lanes4{});   // the pad entry #F stays 0
    s.Q.resize(std::size_t(ne));
    s.tier.resize(std::size_t(nf));
    s.lambda.resize(std::size_t(nv));
    s.near.resize(std::size_t(nf));
  }
  auto lanes = [](std::vector<Lanes4>& v) { return reinterpret_cast<xsr_d4*>(v.data()); };
  xsr_d4 *T = lanes(s.T), *Q = lanes(s.Q), *tier = lanes(s.tier), *lambda = lanes(s.lambda);
  const xsr_d4 X[3] = {{x[0][0], x[1][0], x[2][0], x[3][0]},
                       {x[0][1], x[1][1], x[2][1], x[3][1]},
                       {x[0][2], x[1][2], x[2][2], x[3][2]}};
  const bool far = far_field > 0.0 && int(t.cx.size()) == nf;
  int n = 0;   // the nearer triangles of some point, listed in s.near
  if (far) {
    tier_pass(t, X, far_field, T, tier);
    edge_pass(t, X, T, Q);
    gather_pass(t, Q, lambda);
    for (int f = 0; f < nf; ++f) {   // branch-free compaction
      s.near[std::size_t(n)] = f;
      n += xsr_any4(tier[f] != 1.0);
    }
  } else {
    std::fill(s.lambda.begin(), s.lambda.end(), Lanes4{});
    for (int f = 0; f < nf; ++f) s.near[std::size_t(n++)] = f;
  }
  near_pass(c, s.near.data(), n, far ? tier : nullptr, X, eps, lambda);
  lift_pass(c, t, X, lambda, how == Interpolation::linear, out);
}

double hermite_mvc_3(const CellBoundary<3>& c, const CellTables3& t, const Vec<3>& x, Interpolation how, double eps,
                     double far_field, Scratch3& s) {
  const Vec<3> xs[4] = {x, x, x, x};
  double out[4];
  hermite_mvc_3x4(c, t, xs, how, eps, far_field, s, out);
  return out[0];
}

}  // namespace xsr
