// The .csl sections file of OReX / Bermano et al. (3D only): docs/formats.md.
#include "xsr/io/sections_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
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
  const long labels = t.count("", "the number of labels");
  if (labels > 2)
    throw InputError(name, "", std::to_string(labels) + " labels: materials (more than 2 labels) are not supported; "
                               "only inside/outside (2 labels) is");

  Sections<3> out;
  double max_offset = 0;
  long projected = 0;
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
      t.integer(cw, "the component's label");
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
    out.sections.push_back(std::move(sec));
  }
  if (t.next(tok))
    throw InputError(name, "", "line " + std::to_string(t.line()) + ": data after the last plane ('" + tok +
                                   "'): the header says " + std::to_string(planes) + " planes");
  const double diag = all.isEmpty() ? 0.0 : all.diagonal().norm();
  if (max_offset > 1e-6 * diag)
    warn(name + ": " + std::to_string(projected) + " vertices were off their plane, by up to " + num(max_offset) +
         "; they were projected onto it");
  return out;
}

std::string to_csl(const Sections<3>& s) {
  std::string o = "CSLC\n" + std::to_string(s.sections.size()) + " 2\n";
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
    // Nesting: depth = how many other contours contain this one (tested at its first vertex).
    const std::vector<std::vector<std::size_t>> containers = containing_rings(flat);

    o += "\n" + std::to_string(k + 1) + " " + std::to_string(nv) + " " + std::to_string(m) + " " + num(n[0]) + " " +
         num(n[1]) + " " + num(n[2]) + " " + num(0.0 - n.dot(sec.origin)) + "\n\n";
    std::string comps;
    Eigen::Index base = 0;
    for (std::size_t c = 0; c < m; ++c) {
      const Points<3>& P = sec.contours[c];
      const bool hole = containers[c].size() % 2 == 1;
      long parent = -1;
      for (std::size_t j : containers[c])
        if (containers[j].size() % 2 == 0 && (parent < 0 || std::abs(area[j]) < std::abs(area[std::size_t(parent)])))
          parent = long(j);
      // Outer rings counter-clockwise, holes clockwise; keep the first vertex first.
      const bool reverse = hole ? area[c] > 0 : area[c] < 0;
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const Eigen::Index src = reverse ? (P.rows() - i) % P.rows() : i;
        o += num(P(src, 0)) + " " + num(P(src, 1)) + " " + num(P(src, 2)) + "\n";
      }
      comps += std::to_string(P.rows());
      if (hole && parent >= 0) comps += "h" + std::to_string(parent);
      comps += " 1";
      for (Eigen::Index i = 0; i < P.rows(); ++i) comps += " " + std::to_string(base + i);
      comps += "\n";
      base += P.rows();
    }
    o += m ? "\n" + comps : "";
  }
  return o;
}

}  // namespace xsr
