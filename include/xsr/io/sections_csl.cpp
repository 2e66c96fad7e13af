// The .csl sections file of OReX / Bermano et al. (3D only): docs/formats.md.
#include "xsr/io/sections_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"
#include "xsr/io/text_io.h"

namespace xsr {
namespace {

using detail::num;
using detail::section_where;

// Whitespace-separated tokens with their line numbers, for messages that point into the file.
class CslTokens {
 public:
  CslTokens(const std::string& text, const std::string& name) : text_(text), name_(name) {}

  // Next token or false at the end of the text.
  bool next(std::string& tok) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    tok.assign(text_, start, pos_ - start);
    return true;
  }
  std::string take(const std::string& where, const std::string& what) {
    std::string tok;
    if (!next(tok)) throw InputError(name_, where, "the file ends early (line " + std::to_string(line_) + "): expected " + what);
    return tok;
  }
  [[noreturn]] void bad(const std::string& where, const std::string& what, const std::string& tok) const {
    throw InputError(name_, where, "line " + std::to_string(line_) + ": expected " + what + ", found '" + tok + "'");
  }
  long integer(const std::string& where, const std::string& what) {
    const std::string tok = take(where, what);
    long v = 0;
    if (!parse_integer(tok, v)) bad(where, what, tok);
    return v;
  }
  long count(const std::string& where, const std::string& what) {
    const std::string tok = take(where, what);
    long v = 0;
    if (!parse_integer(tok, v) || v < 0) bad(where, what + " (a count, >= 0)", tok);
    return v;
  }
  double real(const std::string& where, const std::string& what) {
    const std::string tok = take(where, what);
    const char* b = tok.data();
    const char* e = b + tok.size();
    if (b != e && *b == '+') ++b;   // from_chars does not take a leading '+'
    double v = 0;
    const auto r = std::from_chars(b, e, v);
    if (r.ec == std::errc::result_out_of_range && r.ptr == e)
      throw InputError(name_, where, "line " + std::to_string(line_) + ": " + what + " is not a finite number ('" + tok + "')");
    if (r.ec != std::errc() || r.ptr != e) bad(where, what + " (a number)", tok);
    if (!std::isfinite(v))
      throw InputError(name_, where, "line " + std::to_string(line_) + ": " + what + " is not a finite number ('" + tok + "')");
    return v;
  }
  int line() const { return line_; }
  // Each token needs at least 2 characters (itself and a separator): caps counts read from the
  // file before anything is allocated for them. `items` of `per` tokens each; divides rather
  // than multiplies, so a huge count cannot overflow.
  bool can_hold(long items, long per = 1) const { return items <= (long(text_.size() - pos_) / 2 + 1) / per; }
  static bool parse_integer(const std::string& tok, long& v) {
    const char* b = tok.data();
    const char* e = b + tok.size();
    if (b != e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    return r.ec == std::errc() && r.ptr == e && b != e;
  }

 private:
  const std::string& text_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

Sections<3> parse_csl(const std::string& text, const std::string& name, const WarningCallback& warn) {
  CslTokens t(text, name);
  std::string tok;
  if (!t.next(tok) || tok != "CSLC") throw InputError(name, "", "not a CSL file: the header 'CSLC' is missing");
  const long planes = t.count("", "the number of planes");
  // The labels 0 (the outside) to labels - 1; an upper bound only: what the components use
  // decides (one label: a binary file, its sections without labels).
  const long labels = t.count("", "the number of labels");

  Sections<3> out;
  double max_offset = 0;
  long projected = 0;
  bool labelled = false;               // some component's label is not 1
  long outside = 0, beyond = 0;        // non-hole components of label 0; labels >= the header's count
  long largest = 0;
  Box<3> all;
  for (long k = 0; k < planes; ++k) {
    std::string where = section_where(std::size_t(k));
    const long index = t.integer(where, "the plane index");
    where += " (plane " + std::to_string(index) + ")";
    const long nv = t.count(where, "the number of vertices");
    const long nc = t.count(where, "the number of components");
    Eigen::Vector4d abcd;
    for (int a = 0; a < 4; ++a) abcd[a] = t.real(where, std::string("plane coefficient ") + "ABCD"[a]);
    const double len = abcd.head<3>().stableNorm();   // no overflow for huge coefficients
    if (!(len > 0)) throw InputError(name, where, "the plane's normal (A, B, C) is zero");
    const Vec<3> n = abcd.head<3>() / len;
    const double d = abcd[3] / len;

    if (!t.can_hold(nv, 3)) throw InputError(name, where, "the file ends early: it is too short for " + std::to_string(nv) + " vertices");
    Points<3> V(nv, 3);
    Vec<3> centroid = Vec<3>::Zero();
    for (long i = 0; i < nv; ++i) {
      Vec<3> p;
      for (int a = 0; a < 3; ++a) p[a] = t.real(where, "coordinate " + std::to_string(a) + " of vertex " + std::to_string(i));
      all.extend(p);
      centroid += p;
      const double off = n.dot(p) + d;
      if (off != 0) {
        max_offset = std::max(max_offset, std::abs(off));
        ++projected;
      }
      V.row(i) = (p - off * n).transpose();
    }
    Section<3> sec;
    std::vector<long> holes;   // per component its hole parent, -1 for none
    sec.normal = n;
    const Vec<3> c = nv ? Vec<3>(centroid / double(nv)) : Vec<3>::Zero();
    sec.origin = c - (n.dot(c) + d) * n;

    for (long j = 0; j < nc; ++j) {
      const std::string cw = where + ", contour " + std::to_string(j);
      const std::string head = t.take(cw, "the component's size ('<n>' or '<n>h<parent>')");
      const auto h = head.find_first_of("hH");
      long size = 0, parent = -1;
      if (!CslTokens::parse_integer(head.substr(0, h), size) || size < 0 ||
          (h != std::string::npos && !CslTokens::parse_integer(head.substr(h + 1), parent)))
        t.bad(cw, "the component's size ('<n>' or '<n>h<parent>')", head);
      if (h != std::string::npos && (parent < 0 || parent >= nc || parent == j))
        throw InputError(name, cw, "line " + std::to_string(t.line()) + ": hole parent " + std::to_string(parent) +
                                       " is not another component of this plane (it has " + std::to_string(nc) + ")");
      const long label = t.integer(cw, "the component's label");
      if (label < 0)
        throw InputError(name, cw, "line " + std::to_string(t.line()) + ": label " + std::to_string(label) +
                                       " is negative (labels are 0, the outside, and up)");
      if (label > std::numeric_limits<int>::max())
        throw InputError(name, cw, "line " + std::to_string(t.line()) + ": label " + std::to_string(label) +
                                       " is too large (at most " + std::to_string(std::numeric_limits<int>::max()) + ")");
      if (h == std::string::npos) {
        outside += label == 0;
        if (label >= labels) {
          ++beyond;
          largest = std::max(largest, label);
        }
      }
      // A hole takes its parent's label (below), so that it is a hole of it.
      holes.push_back(h == std::string::npos ? -1 : parent);
      sec.labels.push_back(int(label));
      if (!t.can_hold(size)) throw InputError(name, cw, "the file ends early: it is too short for " + std::to_string(size) + " vertex indices");
      Points<3> P(size, 3);
      for (long i = 0; i < size; ++i) {
        const long vi = t.integer(cw, "vertex index " + std::to_string(i));
        if (vi < 0 || vi >= nv)
          throw InputError(name, cw, "line " + std::to_string(t.line()) + ": vertex index " + std::to_string(vi) +
                                         " is out of range (the plane has " + std::to_string(nv) + " vertices)");
        P.row(i) = V.row(vi);
      }
      sec.contours.push_back(std::move(P));
    }
    // Holes take the label of the component they are a hole of, following parents of parents
    // (at most nc steps: a cycle of holes keeps the label of the component it stops at).
    const std::vector<int> given = sec.labels;
    for (std::size_t j = 0; j < holes.size(); ++j) {
      long p = long(j);
      for (long steps = 0; holes[std::size_t(p)] >= 0 && steps < nc; ++steps) p = holes[std::size_t(p)];
      sec.labels[j] = given[std::size_t(p)];
    }
    for (int l : sec.labels) labelled = labelled || l != 1;
    out.sections.push_back(std::move(sec));
  }
  if (t.next(tok))
    throw InputError(name, "", "line " + std::to_string(t.line()) + ": data after the last plane ('" + tok +
                                   "'): the header says " + std::to_string(planes) + " planes");
  // One label (1) in the whole file: binary, the sections without labels (as before labels).
  if (!labelled)
    for (Section<3>& sec : out.sections) sec.labels.clear();
  if (outside > 0)
    warn(name + ": " + std::to_string(outside) + (outside == 1 ? " component has" : " components have") +
         " label 0, the outside: " + (outside == 1 ? "it is read as a hole" : "they are read as holes"));
  if (beyond > 0)
    warn(name + ": " + std::to_string(beyond) + (beyond == 1 ? " component has a label" : " components have labels") +
         " beyond the header's " + std::to_string(labels) + " labels (0 to " + std::to_string(labels - 1) +
         "), up to " + std::to_string(largest) + (beyond == 1 ? "; it is" : "; they are") + " read as given");
  const double diag = all.isEmpty() ? 0.0 : all.diagonal().norm();
  if (max_offset > 1e-6 * diag)
    warn(name + ": " + std::to_string(projected) + " vertices were off their plane, by up to " + num(max_offset) +
         "; they were projected onto it");
  return out;
}

namespace {

// How to_csl writes one contour: as a hole of `parent` (>= 0) or as a component of its own,
// with `label`.
struct CslComponent {
  long parent = -1;
  long label = 1;
  bool hole = false;   // written clockwise
};

// Without labels: even-odd nesting. A contour inside an odd number of others is a hole of the
// smallest contour of even depth that contains it (none: a clockwise component of its own).
std::vector<CslComponent> binary_components(const std::vector<std::vector<std::size_t>>& containers,
                                            const std::vector<double>& area) {
  std::vector<CslComponent> out(containers.size());
  for (std::size_t c = 0; c < containers.size(); ++c) {
    out[c].hole = containers[c].size() % 2 == 1;
    if (!out[c].hole) continue;
    for (std::size_t j : containers[c])
      if (containers[j].size() % 2 == 0 &&
          (out[c].parent < 0 || std::abs(area[j]) < std::abs(area[std::size_t(out[c].parent)])))
        out[c].parent = long(j);
  }
  return out;
}

// With labels (Section's semantics): the innermost contour around c is the container of
// greatest depth below c's (ties: the smallest), `around` the label of the region there; c is a
// hole when its label is 0 or `around`, and then the label around its parent returns inside it.
// Every contour that is not a hole is written with its label. A hole is written as a hole of the
// smallest such component that contains it and has the label `around` (the reader gives a hole
// its parent's label: the same hole again); a hole with none (around = 0: a label 0 where the
// outside is) is written as a component of the label it leaves inside, which reads back the same.
std::vector<CslComponent> labelled_components(const std::vector<std::vector<std::size_t>>& containers,
                                              const std::vector<double>& area, const std::vector<int>& label) {
  const std::size_t m = containers.size();
  std::vector<std::size_t> order(m);
  for (std::size_t c = 0; c < m; ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return containers[a].size() < containers[b].size(); });
  std::vector<long> parent(m, -1);
  std::vector<int> around(m, 0), inside(m, 0);
  std::vector<CslComponent> out(m);
  for (std::size_t c : order) {
    for (std::size_t j : containers[c]) {
      if (containers[j].size() >= containers[c].size()) continue;   // crossing contours: no cycle
      const long p = parent[c];
      if (p < 0 || containers[j].size() > containers[std::size_t(p)].size() ||
          (containers[j].size() == containers[std::size_t(p)].size() && std::abs(area[j]) < std::abs(area[std::size_t(p)])))
        parent[c] = long(j);
    }
    const long p = parent[c];
    around[c] = p < 0 ? 0 : inside[std::size_t(p)];
    const bool hole = label[c] == 0 || label[c] == around[c];
    inside[c] = !hole ? label[c] : p < 0 ? 0 : around[std::size_t(p)];
    out[c].label = hole ? inside[c] : label[c];
    if (hole && around[c] != 0)
      for (std::size_t j : containers[c])
        if (containers[j].size() < containers[c].size() && !out[j].hole && out[j].label == around[c] &&
            (out[c].parent < 0 || std::abs(area[j]) < std::abs(area[std::size_t(out[c].parent)])))
          out[c].parent = long(j);
    if (out[c].parent >= 0) {
      out[c].hole = true;
      out[c].label = around[c];
    }
  }
  return out;
}

}  // namespace

std::string to_csl(const Sections<3>& s) {
  // The header's label count: 2 (outside and inside) without labels, else the largest label + 1.
  long labels = 2;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const Section<3>& sec = s.sections[k];
    if (!sec.labels.empty() && sec.labels.size() != sec.contours.size())
      throw InputError("", section_where(k), std::to_string(sec.labels.size()) + " labels for " +
                                                 std::to_string(sec.contours.size()) +
                                                 " contours: one label per contour, or none");
    for (std::size_t c = 0; c < sec.labels.size(); ++c) {
      if (sec.labels[c] < 0)
        throw InputError("", section_where(k) + ", contour " + std::to_string(c),
                         "label " + std::to_string(sec.labels[c]) + " cannot be written: labels are at least 0");
      labels = std::max(labels, long(sec.labels[c]) + 1);
    }
  }
  std::string o = "CSLC\n" + std::to_string(s.sections.size()) + " " + std::to_string(labels) + "\n";
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const Section<3>& sec = s.sections[k];
    const Vec<3> n = sec.normal.normalized();
    Vec<3> u, v;
    plane_frame(n, u, v);
    const std::size_t m = sec.contours.size();
    const std::vector<Points<2>> flat = to_frame(sec.contours, u, v);
    std::vector<double> area(m);
    Eigen::Index nv = 0;
    for (std::size_t c = 0; c < m; ++c) {
      area[c] = signed_area(flat[c]);
      nv += sec.contours[c].rows();
    }
    // Nesting: which other contours contain this one (tested at its first vertex).
    const std::vector<std::vector<std::size_t>> containers = containing_rings(flat);
    const std::vector<CslComponent> comp =
        sec.labels.empty() ? binary_components(containers, area) : labelled_components(containers, area, sec.labels);

    o += "\n" + std::to_string(k + 1) + " " + std::to_string(nv) + " " + std::to_string(m) + " " + num(n[0]) + " " +
         num(n[1]) + " " + num(n[2]) + " " + num(0.0 - n.dot(sec.origin)) + "\n\n";
    std::string comps;
    Eigen::Index base = 0;
    for (std::size_t c = 0; c < m; ++c) {
      const Points<3>& P = sec.contours[c];
      // Outer rings counter-clockwise, holes clockwise; keep the first vertex first.
      const bool reverse = comp[c].hole ? area[c] > 0 : area[c] < 0;
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const Eigen::Index src = reverse ? (P.rows() - i) % P.rows() : i;
        o += num(P(src, 0)) + " " + num(P(src, 1)) + " " + num(P(src, 2)) + "\n";
      }
      comps += std::to_string(P.rows());
      if (comp[c].parent >= 0) comps += "h" + std::to_string(comp[c].parent);
      comps += " " + std::to_string(comp[c].label);
      for (Eigen::Index i = 0; i < P.rows(); ++i) comps += " " + std::to_string(base + i);
      comps += "\n";
      base += P.rows();
    }
    o += m ? "\n" + comps : "";
  }
  return o;
}

}  // namespace xsr
