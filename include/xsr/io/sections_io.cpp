#include "xsr/io/sections_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"

namespace xsr {
namespace {

using json = nlohmann::json;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot read the file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "error while reading the file");
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the file");
}

std::string extension(const std::string& path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Shortest text that reads back to the same double.
std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string section_where(std::size_t k) { return "section " + std::to_string(k); }
std::string contour_where(std::size_t k, std::size_t c) {
  return section_where(k) + ", contour " + std::to_string(c);
}

// ---------------------------------------------------------------------------------------------
// JSON

// nlohmann rejects numbers that overflow a double (1e999) with no position. We swap such a token
// for a marker string and parse again, so the field check can name the section that holds it.
const std::string kNonFinite = "xsr-nonfinite:";

bool is_number_char(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
}

// Replaces the first occurrence of the number token `tok` outside strings by a marker string.
bool mark_overflow(std::string& text, const std::string& tok) {
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') { in_string = true; continue; }
    if (text.compare(i, tok.size(), tok) == 0 && (i == 0 || !is_number_char(text[i - 1])) &&
        (i + tok.size() == text.size() || !is_number_char(text[i + tok.size()]))) {
      text.replace(i, tok.size(), "\"" + kNonFinite + tok + "\"");
      return true;
    }
  }
  return false;
}

std::string strip_json_prefix(const std::string& what) {
  const auto p = what.find("] ");
  return p == std::string::npos ? what : what.substr(p + 2);
}

json parse_json_text(std::string text, const std::string& name) {
  for (int tries = 0;; ++tries) {
    try {
      return json::parse(text);
    } catch (const json::parse_error& e) {
      throw InputError(name, "", "malformed JSON: " + strip_json_prefix(e.what()));
    } catch (const json::exception& e) {
      const std::string msg = strip_json_prefix(e.what());
      const auto a = msg.find('\''), b = msg.rfind('\'');
      if (tries >= 100 || a == std::string::npos || b <= a ||
          !mark_overflow(text, msg.substr(a + 1, b - a - 1)))
        throw InputError(name, "", "malformed JSON: " + msg + " (numbers must be finite)");
    }
  }
}

const json& field(const json& obj, const char* key, const std::string& name, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(name, where, std::string("missing field \"") + key + "\"");
  return *it;
}

double number(const json& v, const std::string& name, const std::string& where, const std::string& what) {
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    if (s.compare(0, kNonFinite.size(), kNonFinite) == 0)
      throw InputError(name, where, what + " is not a finite number (" + s.substr(kNonFinite.size()) + ")");
  }
  if (!v.is_number()) throw InputError(name, where, what + " must be a number, not " + v.type_name());
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(name, where, what + " is not a finite number");
  return x;
}

template <int D>
Vec<D> vector(const json& v, const std::string& name, const std::string& where, const std::string& what) {
  if (!v.is_array())
    throw InputError(name, where, what + " must be an array of " + std::to_string(D) + " numbers, not " + v.type_name());
  if (v.size() != std::size_t(D))
    throw InputError(name, where, what + " has " + std::to_string(v.size()) + " numbers; expected " +
                                      std::to_string(D) + " in a " + std::to_string(D) + "D file");
  Vec<D> x;
  for (int a = 0; a < D; ++a) x[a] = number(v[a], name, where, what + "[" + std::to_string(a) + "]");
  return x;
}

template <int D>
Sections<D> sections_from_json(const json& root, const std::string& name) {
  Sections<D> out;
  const json& secs = field(root, "sections", name, "");
  if (!secs.is_array()) throw InputError(name, "", std::string("\"sections\" must be an array, not ") + secs.type_name());
  out.sections.reserve(secs.size());
  for (std::size_t k = 0; k < secs.size(); ++k) {
    const std::string where = section_where(k);
    const json& js = secs[k];
    if (!js.is_object()) throw InputError(name, where, std::string("a section must be an object, not ") + js.type_name());
    Section<D> sec;
    sec.origin = vector<D>(field(js, "origin", name, where), name, where, "origin");
    const Vec<D> n = vector<D>(field(js, "normal", name, where), name, where, "normal");
    const double len = n.stableNorm();   // no overflow for huge components
    if (!(len > 0)) throw InputError(name, where, "the normal is zero");
    sec.normal = n / len;
    const json& jc = field(js, "contours", name, where);
    if (!jc.is_array()) throw InputError(name, where, std::string("\"contours\" must be an array, not ") + jc.type_name());
    for (std::size_t c = 0; c < jc.size(); ++c) {
      const std::string cw = contour_where(k, c);
      const json& pts = jc[c];
      if (!pts.is_array()) throw InputError(name, cw, std::string("a contour must be an array of points, not ") + pts.type_name());
      if (D == 2 && pts.size() != 2)
        throw InputError(name, cw, "has " + std::to_string(pts.size()) +
                                       " points; a 2D contour is one inside interval: exactly 2 points");
      Points<D> P(Eigen::Index(pts.size()), D);
      for (std::size_t i = 0; i < pts.size(); ++i)
        P.row(Eigen::Index(i)) = vector<D>(pts[i], name, cw, "point " + std::to_string(i)).transpose();
      sec.contours.push_back(std::move(P));
    }
    out.sections.push_back(std::move(sec));
  }
  const auto dom = root.find("domain");
  if (dom != root.end()) {
    if (!dom->is_object()) throw InputError(name, "domain", std::string("must be an object, not ") + dom->type_name());
    const Vec<D> lo = vector<D>(field(*dom, "min", name, "domain"), name, "domain", "min");
    const Vec<D> hi = vector<D>(field(*dom, "max", name, "domain"), name, "domain", "max");
    for (int a = 0; a < D; ++a)
      if (lo[a] > hi[a]) throw InputError(name, "domain", "min exceeds max on axis " + std::to_string(a));
    out.domain = Box<D>(lo, hi);
  }
  return out;
}

void check_finite(double x, const std::string& where) {
  if (!std::isfinite(x)) throw InputError("", where, "a non-finite number cannot be written to JSON");
}

template <int D>
std::string json_vec(const Vec<D>& v, const std::string& where) {
  std::string s = "[";
  for (int a = 0; a < D; ++a) {
    check_finite(v[a], where);
    s += (a ? ", " : "") + num(v[a]);
  }
  return s + "]";
}

// ---------------------------------------------------------------------------------------------
// CSL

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

// ---------------------------------------------------------------------------------------------

AnySections parse_sections_json(const std::string& text, const std::string& name) {
  const json root = parse_json_text(text, name);
  if (!root.is_object()) throw InputError(name, "", std::string("the top level must be a JSON object, not ") + root.type_name());
  const json& jd = field(root, "dimension", name, "");
  if (!jd.is_number_integer() || (jd.get<long>() != 2 && jd.get<long>() != 3))
    throw InputError(name, "", "\"dimension\" must be 2 or 3, not " + jd.dump());
  AnySections out;
  out.dimension = jd.get<int>();
  if (out.dimension == 2) out.s2 = sections_from_json<2>(root, name);
  else out.s3 = sections_from_json<3>(root, name);
  return out;
}

template <int D>
std::string to_json(const Sections<D>& s) {
  std::string o = "{\n  \"dimension\": " + std::to_string(D) + ",\n  \"sections\": [";
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const Section<D>& sec = s.sections[k];
    const std::string where = section_where(k);
    o += k ? ",\n" : "\n";
    o += "    {\"origin\": " + json_vec<D>(sec.origin, where) + ", \"normal\": " + json_vec<D>(sec.normal, where) +
         ",\n     \"contours\": [";
    for (std::size_t c = 0; c < sec.contours.size(); ++c) {
      const Points<D>& P = sec.contours[c];
      o += c ? ",\n       [" : "\n       [";
      for (Eigen::Index i = 0; i < P.rows(); ++i)
        o += (i ? ", " : "") + json_vec<D>(P.row(i).transpose(), contour_where(k, c));
      o += "]";
    }
    o += sec.contours.empty() ? "]}" : "\n     ]}";
  }
  o += s.sections.empty() ? "]" : "\n  ]";
  if (s.domain)
    o += ",\n  \"domain\": {\"min\": " + json_vec<D>(s.domain->min(), "domain") +
         ", \"max\": " + json_vec<D>(s.domain->max(), "domain") + "}";
  return o + "\n}\n";
}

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
    std::vector<Points<2>> flat(m);
    std::vector<double> area(m);
    Eigen::Index nv = 0;
    for (std::size_t c = 0; c < m; ++c) {
      const Points<3>& P = sec.contours[c];
      flat[c] = to_frame(P, u, v);
      area[c] = signed_area(flat[c]);
      nv += P.rows();
    }
    // Nesting: depth = how many other contours contain this one (tested at its first vertex).
    std::vector<std::vector<std::size_t>> containers(m);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j)
        if (i != j && flat[i].rows() > 0 && flat[j].rows() >= 3 && contains_point(flat[j], flat[i].row(0).transpose()))
          containers[i].push_back(j);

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

AnySections read_any_sections(const std::string& path, const WarningCallback& warn) {
  const std::string ext = extension(path);
  if (ext != ".json" && ext != ".csl")
    throw InputError(path, "", "unknown sections format '" + ext + "': expected .json or .csl");
  const std::string text = read_text(path);
  AnySections out;
  if (ext == ".json") {
    out = parse_sections_json(text, path);
  } else {
    out.dimension = 3;
    out.s3 = parse_csl(text, path, warn);
  }
  out.s2.source = out.s3.source = path;
  return out;
}

template <int D>
Sections<D> read_sections(const std::string& path, const WarningCallback& warn) {
  AnySections a = read_any_sections(path, warn);
  if (a.dimension != D)
    throw InputError(path, "", D == 2 ? "expected 2D sections (lines), but the file holds 3D sections"
                                      : "expected 3D sections (planes), but the file holds 2D sections");
  if constexpr (D == 2) return std::move(a.s2);
  else return std::move(a.s3);
}

template <int D>
void write_sections(const std::string& path, const Sections<D>& s) {
  const std::string ext = extension(path);
  if (ext == ".json") return write_text(path, to_json(s));
  if (ext == ".csl") {
    if constexpr (D == 3) return write_text(path, to_csl(s));
    throw InputError(path, "", "the .csl format holds 3D sections only; write 2D sections as .json");
  }
  throw InputError(path, "", "unknown sections format '" + ext + "': expected .json or .csl");
}

template std::string to_json<2>(const Sections<2>&);
template std::string to_json<3>(const Sections<3>&);
template void write_sections<2>(const std::string&, const Sections<2>&);
template void write_sections<3>(const std::string&, const Sections<3>&);
template Sections<2> read_sections<2>(const std::string&, const WarningCallback&);
template Sections<3> read_sections<3>(const std::string&, const WarningCallback&);

}  // namespace xsr
