#include "xsr/interpolate/cell_tables_3.h"

#include <algorithm>
#include <cmath>

// The passes over arrays are compiled twice on x86-64 with GCC, for AVX2 and for the
// baseline, and the loader picks the one the processor runs (the build stays portable).
// The four-lane values (mvc_element4.h) are 32-byte vectors; GCC notes that passing them would
// change the ABI without AVX, but they never cross a call that is not inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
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

// Each triangle's tier (xsr_far_tier: 1 midpoint rule, 2 seven-point rule, 0 exact) and, for
// tier 1, T = h A / 3 (xsr_far_midpoint's c); 0 otherwise.
XSR_VECTORISE void tier_pass(int nf, const double* __restrict cx, const double* __restrict cy, const double* __restrict cz, const double* __restrict d2,
                             const double* __restrict ax, const double* __restrict ay, const double* __restrict az, const double* __restrict av, double theta,
                             double x0, double x1, double x2, double* __restrict T, double* __restrict tier) {
  for (int f = 0; f < nf; ++f) {
    const double dx = cx[f] - x0, dy = cy[f] - x1, dz = cz[f] - x2;
    const double t2 = theta * theta * (dx * dx + dy * dy + dz * dz);
    const double one = 4.0 * d2[f] < t2 ? 1.0 : 0.0, two = d2[f] < t2 ? 1.0 : 0.0;   // branch-free: vectorises
    tier[f] = one + 2.0 * (two - one);
    T[f] = one * (av[f] - (ax[f] * x0 + ay[f] * x1 + az[f] * x2));
  }
}

// The midpoint rule gives vertex i of triangle f the weight T_f (K_a + K_b), a and b its two
// edges at i, K_e = 1 / |m_e - x|^4. Summed over i's triangles, each edge e at i appears once
// per triangle on it: w_i = sum over i's edges of Q_e, Q_e = K_e (T_f1 + T_f2) (f1, f2: e's
// two triangles; CellTables3::pad stands for none). The floor keeps Q finite for an edge
// through x, whose triangles are never far (T = 0).
XSR_VECTORISE void edge_pass(int ne, const double* __restrict mx, const double* __restrict my,
                             const double* __restrict mz, const int* __restrict f1, const int* __restrict f2,
                             const double* __restrict T, double x0, double x1, double x2, double* __restrict Q) {
  for (int e = 0; e < ne; ++e) {
    const double dx = mx[e] - x0, dy = my[e] - x1, dz = mz[e] - x2;
    const double m2 = dx * dx + dy * dy + dz * dz, m4 = m2 * m2;
    Q[e] = (T[f1[e]] + T[f2[e]]) / (m4 > 1e-280 ? m4 : 1e-280);
  }
}

// lambda_i = the sum of Q over vertex i's edges, four vertices side by side
// (CellTables3::start) so that four sums advance at once.
XSR_VECTORISE void gather_pass(int slices, const int* __restrict start, const int* __restrict count,
                               const int* __restrict edge, const double* __restrict Q, double* __restrict lambda) {
  for (int g = 0; g < slices; ++g) {
    double acc[4] = {0.0, 0.0, 0.0, 0.0};
    const int* e = edge + start[g];
    for (int k = 0; k < count[g]; ++k)
      for (int l = 0; l < 4; ++l) acc[l] += Q[e[4 * k + l]];
    for (int l = 0; l < 4; ++l) lambda[4 * g + l] = acc[l];
  }
}

// The nearer triangles (list[0 .. n)) at four points at once: the 7-point rule and the exact
// formula as mvc_element4.h's four-lane forms, added to each point's lambda. tier: the four
// points' tiers (tier[l * nf + f]), or null for "every triangle exact". A lane whose point is on
// a vertex or inside a triangle takes the scalar formula, and from then on nothing more (its
// coordinates are that triangle's).
XSR_VECTORISE void near_pass(const CellBoundary<3>& c, const int* __restrict list, int n, const double* __restrict tier,
                             const Vec<3>* x, double eps, double* const* lambda) {
  const int nf = int(c.F.rows()), nv = int(c.V.rows());
  const xsr_d4 X[3] = {{x[0][0], x[1][0], x[2][0], x[3][0]},
                       {x[0][1], x[1][1], x[2][1], x[3][1]},
                       {x[0][2], x[1][2], x[2][2], x[3][2]}};
  xsr_m4 done = XSR_D4(0.0) != XSR_D4(0.0);
  for (int k = 0; k < n; ++k) {
    const int f = list[k];
    xsr_m4 rule7 = done & ~done, exact = ~done;   // every triangle exact without tiers
    if (tier) {
      const xsr_d4 tv = {tier[f], tier[nf + f], tier[2 * nf + f], tier[3 * nf + f]};
      rule7 = ~done & (tv == 2.0);
      exact = ~done & (tv == 0.0);
    }
    if (!xsr_any4(rule7 | exact)) continue;
    const int v[3] = {c.F(f, 0), c.F(f, 1), c.F(f, 2)};
    xsr_d4 s[9], w[3], sum[3] = {XSR_D4(0.0), XSR_D4(0.0), XSR_D4(0.0)};
    for (int j = 0; j < 3; ++j)
      for (int a = 0; a < 3; ++a) s[3 * j + a] = c.V(v[j], a) - X[a];
    if (xsr_any4(rule7)) {
      element::xsr_far_rule74(s, w);
      for (int j = 0; j < 3; ++j) sum[j] = xsr_select4(sum[j], w[j], rule7);
    }
    if (xsr_any4(exact)) {
      const xsr_m4 special = element::xsr_mvc_triangle4(s, w, eps) & exact;
      for (int j = 0; j < 3; ++j) sum[j] = xsr_select4(sum[j], w[j], exact & ~special);
      for (int l = 0; l < 4; ++l)
        if (special[l]) {
          double sl[9], wl[3];
          for (int q = 0; q < 9; ++q) sl[q] = s[q][l];
          const int status = element::xsr_mvc_triangle(sl, wl, eps);
          if (status == XSR_ON_ELEMENT) {
            std::fill(lambda[l], lambda[l] + nv, 0.0);
            done[l] = -1;
          }
          if (status != XSR_SKIP)
            for (int j = 0; j < 3; ++j) lambda[l][v[j]] += wl[j];
        }
    }
    for (int j = 0; j < 3; ++j)
      for (int l = 0; l < 4; ++l) lambda[l][v[j]] += sum[j][l];
  }
}

// lambda /= sum; mu = G(lambda) by its series (valid for |lambda| < 1/8, the common case);
// h = f_i + g_i . (x - v_i).
XSR_VECTORISE void lift_pass(int nv, double sum, const double* __restrict f, const double* __restrict vx, const double* __restrict vy,
                             const double* __restrict vz, const double* __restrict gx, const double* __restrict gy, const double* __restrict gz, double x0,
                             double x1, double x2, double* __restrict lambda, double* __restrict mu, double* __restrict h) {
  for (int i = 0; i < nv; ++i) {
    const double t = lambda[i] / sum;
    lambda[i] = t;
    const double z = 0.5 * XSR_PI * t, z2 = z * z;
    const double sn =
        z * (1.0 - z2 / 6.0 * (1.0 - z2 / 20.0 * (1.0 - z2 / 42.0 * (1.0 - z2 / 72.0 * (1.0 - z2 / 110.0)))));
    mu[i] = sn * sn;
    h[i] = f[i] + (gx[i] * (x0 - vx[i]) + gy[i] * (x1 - vy[i]) + gz[i] * (x2 - vz[i]));
  }
}

}  // namespace

CellTables3 cell_tables_3(const CellBoundary<3>& c) {
  CellTables3 t;
  t.nv = int(c.V.rows());
  t.nf = int(c.F.rows());
  std::vector<std::int64_t> keys;
  keys.reserve(std::size_t(3 * t.nf));
  auto key = [&](int f, int j) {
    const std::int64_t a = c.F(f, j), b = c.F(f, (j + 1) % 3);
    return std::min(a, b) * t.nv + std::max(a, b);
  };
  for (int f = 0; f < t.nf; ++f)
    for (int j = 0; j < 3; ++j) keys.push_back(key(f, j));
  std::vector<std::int64_t> unique = keys;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  t.ne = int(unique.size());
  t.edges.resize(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k)
    t.edges[k] = int(std::lower_bound(unique.begin(), unique.end(), keys[k]) - unique.begin());
  for (std::int64_t k : unique) {
    const int a = int(k / t.nv), b = int(k % t.nv);
    t.ends.push_back(a);
    t.ends.push_back(b);
    t.mx.push_back((c.V(a, 0) + c.V(b, 0)) / 2.0);   // as far_record: (a + b) / 2
    t.my.push_back((c.V(a, 1) + c.V(b, 1)) / 2.0);
    t.mz.push_back((c.V(a, 2) + c.V(b, 2)) / 2.0);
  }
  if (c.far.size() == std::size_t(t.nf) * XSR_FAR_RECORD)
    for (int f = 0; f < t.nf; ++f) {
      const double* r = c.far.data() + std::size_t(f) * XSR_FAR_RECORD;
      t.cx.push_back(r[0]); t.cy.push_back(r[1]); t.cz.push_back(r[2]); t.d2.push_back(r[3]);
      t.ax.push_back(r[13]); t.ay.push_back(r[14]); t.az.push_back(r[15]); t.av.push_back(r[16]);
    }
  // Each edge's two triangles (an edge with one has the pad triangle #F, whose T is 0; the
  // boundaries are closed, so more than two is not expected and goes to `extra`).
  t.f1.assign(std::size_t(t.ne), t.nf);
  t.f2.assign(std::size_t(t.ne), t.nf);
  for (int f = 0; f < t.nf; ++f)
    for (int j = 0; j < 3; ++j) {
      const int e = t.edges[std::size_t(3 * f + j)];
      if (t.f1[std::size_t(e)] == t.nf) t.f1[std::size_t(e)] = f;
      else if (t.f2[std::size_t(e)] == t.nf) t.f2[std::size_t(e)] = f;
      else t.extra.push_back({e, f});
    }
  // Each vertex's edges, in slices of four vertices padded to the slice's largest count with
  // the pad edge #E, whose Q is 0.
  std::vector<std::vector<int>> around(std::size_t(t.nv));
  for (int e = 0; e < t.ne; ++e) {
    around[std::size_t(t.ends[std::size_t(2 * e)])].push_back(e);
    around[std::size_t(t.ends[std::size_t(2 * e + 1)])].push_back(e);
  }
  t.slices = (t.nv + 3) / 4;
  for (int g = 0; g < t.slices; ++g) {
    std::size_t most = 0;
    for (int l = 0; l < 4 && 4 * g + l < t.nv; ++l) most = std::max(most, around[std::size_t(4 * g + l)].size());
    t.start.push_back(int(t.vertex_edges.size()));
    t.count.push_back(int(most));
    for (std::size_t k = 0; k < most; ++k)
      for (int l = 0; l < 4; ++l) {
        const int i = 4 * g + l;
        t.vertex_edges.push_back(i < t.nv && k < around[std::size_t(i)].size() ? around[std::size_t(i)][k] : t.ne);
      }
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
  const std::size_t stride = std::size_t(4 * t.slices);
  if (s.tables != &t) {
    s.tables = &t;
    s.Q.assign(std::size_t(ne) + 1, 0.0); s.T.assign(std::size_t(nf) + 1, 0.0); s.tier.resize(std::size_t(4 * nf));
    s.lambda.resize(4 * stride); s.near.resize(std::size_t(nf)); s.mu.resize(std::size_t(nv)); s.h.resize(std::size_t(nv));
  }
  double* lambda[4];
  for (int l = 0; l < 4; ++l) lambda[l] = s.lambda.data() + std::size_t(l) * stride;
  const bool far = far_field > 0.0 && int(t.cx.size()) == nf;
  int n = 0;   // the nearer triangles of some point, listed in s.near
  if (far) {
    for (int l = 0; l < 4; ++l) {
      double* tier = s.tier.data() + std::size_t(l) * std::size_t(nf);
      tier_pass(nf, t.cx.data(), t.cy.data(), t.cz.data(), t.d2.data(), t.ax.data(), t.ay.data(), t.az.data(),
                t.av.data(), far_field, x[l][0], x[l][1], x[l][2], s.T.data(), tier);
      edge_pass(ne, t.mx.data(), t.my.data(), t.mz.data(), t.f1.data(), t.f2.data(), s.T.data(), x[l][0], x[l][1],
                x[l][2], s.Q.data());
      for (const auto& [e, f] : t.extra) {
        const double dx = t.mx[std::size_t(e)] - x[l][0], dy = t.my[std::size_t(e)] - x[l][1],
                     dz = t.mz[std::size_t(e)] - x[l][2];
        const double m2 = dx * dx + dy * dy + dz * dz;
        s.Q[std::size_t(e)] += s.T[std::size_t(f)] / std::max(m2 * m2, 1e-280);
      }
      gather_pass(t.slices, t.start.data(), t.count.data(), t.vertex_edges.data(), s.Q.data(), lambda[l]);
    }
    const double* tier = s.tier.data();
    for (int f = 0; f < nf; ++f) {   // branch-free compaction
      s.near[std::size_t(n)] = f;
      n += (tier[f] != 1.0) | (tier[nf + f] != 1.0) | (tier[2 * nf + f] != 1.0) | (tier[3 * nf + f] != 1.0);
    }
  } else {
    for (int l = 0; l < 4; ++l) std::fill(lambda[l], lambda[l] + nv, 0.0);
    for (int f = 0; f < nf; ++f) s.near[std::size_t(n++)] = f;
  }
  near_pass(c, s.near.data(), n, far ? s.tier.data() : nullptr, x, eps, lambda);

  for (int l = 0; l < 4; ++l) {
    double* lam = lambda[l];
    double sum = 0.0;
    for (int i = 0; i < nv; ++i) sum += lam[i];
    if (!(std::fabs(sum) > 0.0) || !std::isfinite(sum)) {
      out[l] = std::nan("");
      continue;
    }
    if (how == Interpolation::linear) {
      double v = 0.0;
      for (int i = 0; i < nv; ++i) v += lam[i] / sum * c.f[i];
      out[l] = v;
      continue;
    }
    lift_pass(nv, sum, c.f.data(), t.vx.data(), t.vy.data(), t.vz.data(), t.gx.data(), t.gy.data(), t.gz.data(),
              x[l][0], x[l][1], x[l][2], lam, s.mu.data(), s.h.data());
    double num = 0.0, den = 0.0, lin = 0.0;
    for (int i = 0; i < nv; ++i) {
      const double li = lam[i];
      lin += li * c.f[i];
      if (li == 0.0) continue;
      const double mu = li < 0.125 && li > -0.125 ? s.mu[std::size_t(i)] : element::xsr_hermite_lift(li);
      num += mu * s.h[std::size_t(i)];
      den += mu;
    }
    out[l] = den > 0.0 ? num / den : lin;
  }
}

double hermite_mvc_3(const CellBoundary<3>& c, const CellTables3& t, const Vec<3>& x, Interpolation how, double eps,
                     double far_field, Scratch3& s) {
  const Vec<3> xs[4] = {x, x, x, x};
  double out[4];
  hermite_mvc_3x4(c, t, xs, how, eps, far_field, s, out);
  return out[0];
}

}  // namespace xsr
