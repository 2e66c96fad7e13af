#include "xsr/interpolate/cell_tables_3.h"

#include <algorithm>
#include <cmath>

// The passes over arrays are compiled twice on x86-64 with GCC, for AVX2 and for the
// baseline, and the loader picks the one the processor runs (the build stays portable).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define XSR_VECTORISE __attribute__((target_clones("avx2", "default")))
#else
#define XSR_VECTORISE
#endif

namespace xsr {
namespace {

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

// The 7-point rule (xsr_far_rule7) for the listed triangles, from their quadrature points
// (CellTables3::q*) and det = 6 (a . v0 - a . x); the weights go to w0, w1, w2 by list entry.
XSR_VECTORISE void rule7_pass(int n, const int* __restrict list, int nf, const double* __restrict qx,
                              const double* __restrict qy, const double* __restrict qz, const double* __restrict ax,
                              const double* __restrict ay, const double* __restrict az, const double* __restrict av,
                              double x0, double x1, double x2, double* __restrict w0, double* __restrict w1,
                              double* __restrict w2) {
  for (int k = 0; k < n; ++k) {
    const int f = list[k];
    const double det = 6.0 * (av[f] - (ax[f] * x0 + ay[f] * x1 + az[f] * x2));
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (int q = 0; q < 7; ++q) {
      const double dx = qx[q * nf + f] - x0, dy = qy[q * nf + f] - x1, dz = qz[q * nf + f] - x2;
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double kq = element::xsr_rule7[q][0] * det / (r2 * r2);
      s0 += kq * element::xsr_rule7[q][1];
      s1 += kq * element::xsr_rule7[q][2];
      s2 += kq * element::xsr_rule7[q][3];
    }
    w0[k] = s0;
    w1[k] = s1;
    w2[k] = s2;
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
  // The 7-point rule's points, point q of triangle f at q * nf + f.
  t.qx.resize(std::size_t(7 * t.nf));
  t.qy.resize(t.qx.size());
  t.qz.resize(t.qx.size());
  for (int f = 0; f < t.nf; ++f)
    for (int q = 0; q < 7; ++q) {
      const double* b = element::xsr_rule7[q] + 1;
      const std::size_t k = std::size_t(q * t.nf + f);
      t.qx[k] = b[0] * c.V(c.F(f, 0), 0) + b[1] * c.V(c.F(f, 1), 0) + b[2] * c.V(c.F(f, 2), 0);
      t.qy[k] = b[0] * c.V(c.F(f, 0), 1) + b[1] * c.V(c.F(f, 1), 1) + b[2] * c.V(c.F(f, 2), 1);
      t.qz[k] = b[0] * c.V(c.F(f, 0), 2) + b[1] * c.V(c.F(f, 1), 2) + b[2] * c.V(c.F(f, 2), 2);
    }
  for (int i = 0; i < t.nv; ++i) {
    t.vx.push_back(c.V(i, 0)); t.vy.push_back(c.V(i, 1)); t.vz.push_back(c.V(i, 2));
    t.gx.push_back(c.G(i, 0)); t.gy.push_back(c.G(i, 1)); t.gz.push_back(c.G(i, 2));
  }
  return t;
}

double hermite_mvc_3(const CellBoundary<3>& c, const CellTables3& t, const Vec<3>& x, Interpolation how, double eps,
                     double far_field, Scratch3& s) {
  const int nv = t.nv, nf = t.nf, ne = t.ne;
  if (s.tables != &t) {
    s.tables = &t;
    s.Q.assign(std::size_t(ne) + 1, 0.0); s.T.assign(std::size_t(nf) + 1, 0.0); s.tier.resize(std::size_t(nf));
    s.lambda.resize(std::size_t(4 * t.slices)); s.w.resize(std::size_t(3 * nf));
    s.near.resize(std::size_t(nf)); s.rule7.resize(std::size_t(nf)); s.mu.resize(std::size_t(nv)); s.h.resize(std::size_t(nv));
    s.vd.resize(std::size_t(nv)); s.vu.resize(std::size_t(3 * nv)); s.edge.resize(std::size_t(3 * ne));
    s.vstamp.assign(std::size_t(nv), 0); s.estamp.assign(std::size_t(ne), 0);
    s.stamp = 0;
  }
  if (++s.stamp == 0) {   // the stamps wrapped around: forget every cached value
    std::fill(s.vstamp.begin(), s.vstamp.end(), 0);
    std::fill(s.estamp.begin(), s.estamp.end(), 0);
    s.stamp = 1;
  }
  const bool far = far_field > 0.0 && int(t.cx.size()) == nf;
  double* lambda = s.lambda.data();
  int n0 = 0, n7 = 0;   // the exact and the 7-point triangles, listed in s.near and s.rule7
  if (far) {
    tier_pass(nf, t.cx.data(), t.cy.data(), t.cz.data(), t.d2.data(), t.ax.data(), t.ay.data(), t.az.data(),
              t.av.data(), far_field, x[0], x[1], x[2], s.T.data(), s.tier.data());
    edge_pass(ne, t.mx.data(), t.my.data(), t.mz.data(), t.f1.data(), t.f2.data(), s.T.data(), x[0], x[1], x[2],
              s.Q.data());
    for (const auto& [e, f] : t.extra) {
      const double dx = t.mx[std::size_t(e)] - x[0], dy = t.my[std::size_t(e)] - x[1], dz = t.mz[std::size_t(e)] - x[2];
      const double m2 = dx * dx + dy * dy + dz * dz;
      s.Q[std::size_t(e)] += s.T[std::size_t(f)] / std::max(m2 * m2, 1e-280);
    }
    gather_pass(t.slices, t.start.data(), t.count.data(), t.vertex_edges.data(), s.Q.data(), lambda);
    for (int f = 0; f < nf; ++f) {   // branch-free compaction
      const double tier = s.tier[std::size_t(f)];
      s.rule7[std::size_t(n7)] = f;
      n7 += tier == 2.0;
      s.near[std::size_t(n0)] = f;
      n0 += tier == 0.0;
    }
    double *w0 = s.w.data(), *w1 = w0 + n7, *w2 = w1 + n7;
    rule7_pass(n7, s.rule7.data(), nf, t.qx.data(), t.qy.data(), t.qz.data(), t.ax.data(), t.ay.data(), t.az.data(),
               t.av.data(), x[0], x[1], x[2], w0, w1, w2);
    for (int k = 0; k < n7; ++k) {
      const int f = s.rule7[std::size_t(k)];
      lambda[c.F(f, 0)] += w0[k];
      lambda[c.F(f, 1)] += w1[k];
      lambda[c.F(f, 2)] += w2[k];
    }
  } else {
    std::fill(lambda, lambda + nv, 0.0);
    for (int f = 0; f < nf; ++f) s.near[std::size_t(n0++)] = f;
  }

  // Near triangles, in F's order as hermite_mvc; each vertex's and each edge's share once.
  bool on_element = false;
  for (int k = 0; k < n0; ++k) {
    const int f = s.near[std::size_t(k)];
    const int v[3] = {c.F(f, 0), c.F(f, 1), c.F(f, 2)};
    double w[3];
    double d[3], u[9], e[9];
    for (int j = 0; j < 3; ++j) {
      const int i = v[j];
      if (s.vstamp[std::size_t(i)] != s.stamp) {
        const double sx = c.V(i, 0) - x[0], sy = c.V(i, 1) - x[1], sz = c.V(i, 2) - x[2];
        const double di = std::sqrt(sx * sx + sy * sy + sz * sz);
        if (di <= eps) {   // x on vertex i: its coordinates are those of the vertex
          std::fill(lambda, lambda + nv, 0.0);
          lambda[i] = 1.0;
          on_element = true;
          break;
        }
        s.vd[std::size_t(i)] = di;
        s.vu[std::size_t(3 * i)] = sx / di; s.vu[std::size_t(3 * i + 1)] = sy / di; s.vu[std::size_t(3 * i + 2)] = sz / di;
        s.vstamp[std::size_t(i)] = s.stamp;
      }
      d[j] = s.vd[std::size_t(i)];
      for (int a = 0; a < 3; ++a) u[3 * j + a] = s.vu[std::size_t(3 * i + a)];
    }
    if (on_element) break;
    static const int opposite[3] = {1, 2, 0};   // the edge opposite vertex i: v1v2, v2v0, v0v1
    for (int i = 0; i < 3; ++i) {
      const int edge = t.edges[std::size_t(3 * f + opposite[i])];
      double* ek = s.edge.data() + 3 * std::size_t(edge);
      if (s.estamp[std::size_t(edge)] != s.stamp) {
        element::xsr_mvc_edge(u + 3 * ((i + 1) % 3), u + 3 * ((i + 2) % 3), ek);
        s.estamp[std::size_t(edge)] = s.stamp;
      }
      e[3 * i] = ek[0]; e[3 * i + 1] = ek[1]; e[3 * i + 2] = ek[2];
    }
    const int status = element::xsr_mvc_triangle_from(d, u, e, w);
    if (status == XSR_ON_ELEMENT) {
      std::fill(lambda, lambda + nv, 0.0);
      for (int j = 0; j < 3; ++j) lambda[v[j]] += w[j];
      on_element = true;
      break;
    }
    if (status == XSR_ACCUMULATE)
      for (int j = 0; j < 3; ++j) lambda[v[j]] += w[j];
  }

  double sum = 0.0;
  for (int i = 0; i < nv; ++i) sum += lambda[i];
  if (!(std::fabs(sum) > 0.0) || !std::isfinite(sum)) return std::nan("");
  if (how == Interpolation::linear) {
    double out = 0.0;
    for (int i = 0; i < nv; ++i) out += lambda[i] / sum * c.f[i];
    return out;
  }
  lift_pass(nv, sum, c.f.data(), t.vx.data(), t.vy.data(), t.vz.data(), t.gx.data(), t.gy.data(), t.gz.data(), x[0],
            x[1], x[2], lambda, s.mu.data(), s.h.data());
  double num = 0.0, den = 0.0, lin = 0.0;
  for (int i = 0; i < nv; ++i) {
    const double l = lambda[i];
    lin += l * c.f[i];
    if (l == 0.0) continue;
    const double mu = l < 0.125 && l > -0.125 ? s.mu[std::size_t(i)] : element::xsr_hermite_lift(l);
    num += mu * s.h[std::size_t(i)];
    den += mu;
  }
  return den > 0.0 ? num / den : lin;
}

}  // namespace xsr
