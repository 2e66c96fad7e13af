// The native JSON sections file (both dimensions): docs/formats.md.
#include "xsr/io/sections_io.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include "xsr/core/error.h"
#include "xsr/io/text_io.h"

namespace xsr {
namespace {

using json = nlohmann::json;
using detail::contour_where;
using detail::num;
using detail::section_where;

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

// Keys the format does not know: kept aside to be named in one warning, since a misspelt
// optional key ("lable", "domian") would otherwise be dropped without a word.
struct UnknownKeys {
  std::size_t count = 0;
  std::string first;   // the first few, with where they are
  void check(const json& obj, std::initializer_list<const char*> known, const std::string& where) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const char* k : known) ok = ok || it.key() == k;
      if (ok) continue;
      if (++count <= 3) first += (count > 1 ? ", " : "") + json(it.key()).dump() + " (" + (where.empty() ? "top level" : where) + ")";
    }
  }
  void report(const std::string& name, const WarningCallback& warn) const {
    if (!count || !warn) return;
    warn((name.empty() ? std::string() : name + ": ") + std::to_string(count) + (count == 1 ? " key" : " keys") +
         " that the format does not know, ignored: " + first + (count > 3 ? " and " + std::to_string(count - 3) + " more" : ""));
  }
};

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

// A contour object's "label": an integer >= 0 (D = 2: >= 1, an interval is never the outside),
// 1 when absent.
template <int D>
int contour_label(const json& obj, const std::string& name, const std::string& where) {
  const auto it = obj.find("label");
  if (it == obj.end()) return 1;
  const int least = D == 2 ? 1 : 0;
  const std::string range = D == 2 ? "an integer of at least 1 (a 2D interval's label is its inside's, never 0 "
                                     "the outside)"
                                   : "an integer of at least 0";
  if (it->is_number_unsigned()) {
    if (it->get<std::uint64_t>() > std::uint64_t(std::numeric_limits<int>::max()))
      throw InputError(name, where, "label " + it->dump() + " is too large (at most " +
                                        std::to_string(std::numeric_limits<int>::max()) + ")");
    if (it->get<std::uint64_t>() >= std::uint64_t(least)) return int(it->get<std::uint64_t>());
  }
  if (it->is_number_integer() || it->is_number_unsigned())
    throw InputError(name, where, "label " + it->dump() + ": must be " + range);
  if (it->is_string() && it->get_ref<const std::string&>().compare(0, kNonFinite.size(), kNonFinite) == 0)
    throw InputError(name, where, "label is not a finite number (" +
                                      it->get_ref<const std::string&>().substr(kNonFinite.size()) + "): must be " + range);
  throw InputError(name, where, "label must be " + range + ", not " +
                                    (it->is_number() ? it->dump() : std::string(it->type_name())));
}

template <int D>
Sections<D> sections_from_json(const json& root, const std::string& name, UnknownKeys& unknown) {
  Sections<D> out;
  const json& secs = field(root, "sections", name, "");
  if (!secs.is_array()) throw InputError(name, "", std::string("\"sections\" must be an array, not ") + secs.type_name());
  out.sections.reserve(secs.size());
  bool labelled = false;   // some contour's label is not 1
  for (std::size_t k = 0; k < secs.size(); ++k) {
    const std::string where = section_where(k);
    const json& js = secs[k];
    if (!js.is_object()) throw InputError(name, where, std::string("a section must be an object, not ") + js.type_name());
    unknown.check(js, {"origin", "normal", "contours"}, where);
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
      // An array of points (label 1), or {"points": [...], "label": K, "normals": [...]}.
      const json* jp = &jc[c];
      const json* jn = nullptr;
      int label = 1;
      if (jp->is_object()) {
        unknown.check(*jp, {"points", "label", "normals"}, cw);
        label = contour_label<D>(*jp, name, cw);
        const auto normals = jp->find("normals");
        if (normals != jp->end()) jn = &*normals;
        jp = &field(*jp, "points", name, cw);
        if (!jp->is_array()) throw InputError(name, cw, std::string("\"points\" must be an array of points, not ") + jp->type_name());
      } else if (!jp->is_array()) {
        throw InputError(name, cw, std::string("a contour must be an array of points or an object "
                                               "{\"points\": [...], \"label\": K}, not ") + jp->type_name());
      }
      // Surface normals: every contour of the section has them, or none does.
      if (c > 0 && (jn != nullptr) != !sec.surface_normals.empty())
        throw InputError(name, cw, jn ? "has \"normals\" but the section's first contours have none (all or none)"
                                      : "has no \"normals\" but the section's first contours have them (all or none)");
      if (jn) {
        if (!jn->is_array()) throw InputError(name, cw, std::string("\"normals\" must be an array of vectors, not ") + jn->type_name());
        if (jn->size() != jp->size())
          throw InputError(name, cw, "has " + std::to_string(jn->size()) + " normals for " + std::to_string(jp->size()) +
                                         " points (one per point)");
        Points<D> G(Eigen::Index(jn->size()), D);
        for (std::size_t i = 0; i < jn->size(); ++i) {
          const Vec<D> n = vector<D>((*jn)[i], name, cw, "normal " + std::to_string(i));
          if (!(n.stableNorm() > 0)) throw InputError(name, cw, "the normal at point " + std::to_string(i) + " is zero");
          G.row(Eigen::Index(i)) = n.transpose();   // as written (bit for bit); validate_sections makes it unit
        }
        sec.surface_normals.push_back(std::move(G));
      }
      const json& pts = *jp;
      labelled = labelled || label != 1;
      sec.labels.push_back(label);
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
  // Labels only when the file has a label other than 1: a single-label file reads as before.
  if (!labelled)
    for (Section<D>& sec : out.sections) sec.labels.clear();
  const auto dom = root.find("domain");
  if (dom != root.end()) {
    if (!dom->is_object()) throw InputError(name, "domain", std::string("must be an object, not ") + dom->type_name());
    unknown.check(*dom, {"min", "max"}, "domain");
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

}  // namespace

AnySections parse_sections_json(const std::string& text, const std::string& name, const WarningCallback& warn) {
  const json root = parse_json_text(text, name);
  if (!root.is_object()) throw InputError(name, "", std::string("the top level must be a JSON object, not ") + root.type_name());
  const json& jd = field(root, "dimension", name, "");
  if (!jd.is_number_integer() || (jd.get<long>() != 2 && jd.get<long>() != 3))
    throw InputError(name, "", "\"dimension\" must be 2 or 3, not " + jd.dump());
  AnySections out;
  out.dimension = jd.get<int>();
  UnknownKeys unknown;
  unknown.check(root, {"dimension", "sections", "domain"}, "");
  if (out.dimension == 2) out.s2 = sections_from_json<2>(root, name, unknown);
  else out.s3 = sections_from_json<3>(root, name, unknown);
  unknown.report(name, warn);   // only for a file that reads: an error says enough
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
    const bool labelled = !sec.labels.empty(), with_normals = !sec.surface_normals.empty();
    if (labelled && sec.labels.size() != sec.contours.size())
      throw InputError("", where, std::to_string(sec.labels.size()) + " labels for " +
                                      std::to_string(sec.contours.size()) + " contours: one label per contour, or none");
    if (with_normals && sec.surface_normals.size() != sec.contours.size())
      throw InputError("", where, std::to_string(sec.surface_normals.size()) + " lists of surface normals for " +
                                      std::to_string(sec.contours.size()) + " contours: one per contour, or none");
    for (std::size_t c = 0; c < sec.contours.size(); ++c) {
      const Points<D>& P = sec.contours[c];
      o += c ? ",\n       " : "\n       ";
      if (labelled) {
        // What the reader takes back: >= 0, and >= 1 for an interval.
        if (sec.labels[c] < (D == 2 ? 1 : 0))
          throw InputError("", contour_where(k, c), "label " + std::to_string(sec.labels[c]) + " cannot be written: " +
                                                        (D == 2 ? "a 2D interval's label is at least 1" : "labels are at least 0"));
        o += "{\"label\": " + std::to_string(sec.labels[c]) + ", \"points\": ";
      } else if (with_normals) {
        o += "{\"points\": ";
      }
      o += "[";
      for (Eigen::Index i = 0; i < P.rows(); ++i)
        o += (i ? ", " : "") + json_vec<D>(P.row(i).transpose(), contour_where(k, c));
      o += "]";
      if (with_normals) {
        const Points<D>& G = sec.surface_normals[c];
        if (G.rows() != P.rows())
          throw InputError("", contour_where(k, c), std::to_string(G.rows()) + " surface normals for " +
                                                        std::to_string(P.rows()) + " points: one per point");
        o += ",\n        \"normals\": [";
        for (Eigen::Index i = 0; i < G.rows(); ++i)
          o += (i ? ", " : "") + json_vec<D>(G.row(i).transpose(), contour_where(k, c));
        o += "]";
      }
      if (labelled || with_normals) o += "}";
    }
    o += sec.contours.empty() ? "]}" : "\n     ]}";
  }
  o += s.sections.empty() ? "]" : "\n  ]";
  if (s.domain)
    o += ",\n  \"domain\": {\"min\": " + json_vec<D>(s.domain->min(), "domain") +
         ", \"max\": " + json_vec<D>(s.domain->max(), "domain") + "}";
  return o + "\n}\n";
}

template std::string to_json<2>(const Sections<2>&);
template std::string to_json<3>(const Sections<3>&);

}  // namespace xsr
