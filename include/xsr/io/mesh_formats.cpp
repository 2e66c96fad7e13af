#include "xsr/io/mesh_formats.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>
#include <system_error>
#include <vector>

#include "xsr/core/error.h"

namespace xsr {
namespace {

bool space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

std::string number(double v) {
  std::ostringstream o;
  o << std::setprecision(15) << v;
  return o.str();
}

// ---- OFF: a header, then one vertex and one face per line ('#' starts a comment) ----

struct OffCursor {
  const std::string& s;
  std::size_t p = 0;
  void skip() {   // whitespace and comment lines
    while (p < s.size()) {
      if (space(s[p])) ++p;
      else if (s[p] == '#') { while (p < s.size() && s[p] != '\n') ++p; }
      else break;
    }
  }
  bool at_end() { skip(); return p >= s.size(); }
  std::string token() {
    skip();
    const std::size_t b = p;
    while (p < s.size() && !space(s[p]) && s[p] != '#') ++p;
    return s.substr(b, p - b);
  }
  std::string line() {   // the rest of the line, without its comment
    skip();
    std::size_t e = s.find('\n', p);
    if (e == std::string::npos) e = s.size();
    std::string l = s.substr(p, e - p);
    p = e;
    const std::size_t hash = l.find('#');
    return hash == std::string::npos ? l : l.substr(0, hash);
  }
};

bool integer(const std::string& t, long long& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
}

// The numbers of one line, each a whole token (a leading '+' allowed).
bool numbers(const std::string& line, std::vector<double>& out, std::string& bad) {
  out.clear();
  std::size_t q = 0;
  while (true) {
    while (q < line.size() && space(line[q])) ++q;
    if (q == line.size()) return true;
    const std::size_t b = q;
    while (q < line.size() && !space(line[q])) ++q;
    const char* first = line.data() + b + (line[b] == '+' && q - b > 1 ? 1 : 0);
    double v = 0.0;
    const auto r = std::from_chars(first, line.data() + q, v);
    if (r.ec != std::errc() || r.ptr != line.data() + q || !std::isfinite(v)) {
      bad = line.substr(b, std::min<std::size_t>(q - b, 40));
      return false;
    }
    out.push_back(v);
  }
}

}  // namespace

PolygonSoup read_off(const std::string& path, const std::string& s) {
  OffCursor c{s};
  const std::string keyword = c.token();
  std::size_t j = 0;
  if (keyword.compare(0, 2, "ST") == 0) j += 2;   // texture coordinates after the normal
  if (j < keyword.size() && keyword[j] == 'C') ++j;   // a colour after the point (or the normal)
  const bool with_normals = j < keyword.size() && keyword[j] == 'N';
  if (with_normals) ++j;
  if (keyword.substr(j) != "OFF") {
    if (keyword.size() > 3 && keyword.compare(keyword.size() - 3, 3, "OFF") == 0)
      throw InputError(path, "header", "'" + keyword.substr(0, 40) + "' is not supported (homogeneous or "
                                       "n-dimensional OFF); write the points as x y z");
    throw InputError(path, "", "not an OFF file (it does not start with OFF)");
  }
  std::string t = c.token();
  if (t == "BINARY")
    throw InputError(path, "", "binary OFF is not supported; write it as ASCII OFF, PLY or STL");
  long long counts[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k, t = c.token())
    if (!integer(t, counts[k]))
      throw InputError(path, "header", "'" + t.substr(0, 40) + "' is not a vertex, face or edge count");
  const long long nv = counts[0], nf = counts[1];
  if (nv < 0 || nf < 0) throw InputError(path, "header", "a negative vertex or face count");
  c.p -= t.size();   // the token after the counts starts the first vertex

  PolygonSoup out;
  std::vector<double> entries;
  // The numbers of the next vertex or face line, the i-th of the `count` the header announces.
  auto next_line = [&](const char* one, const char* many, long long count, long long i) {
    if (c.at_end())
      throw InputError(path, "", "the header announces " + std::to_string(count) + " " + many +
                                     ", the file ends after " + std::to_string(i));
    std::string bad;
    if (!numbers(c.line(), entries, bad))
      throw InputError(path, one + (" " + std::to_string(i)), "'" + bad + "' is not a finite number");
    return one + (" " + std::to_string(i));
  };
  for (long long i = 0; i < nv; ++i) {
    const std::string place = next_line("vertex", "vertices", nv, i);
    // x y z, then (NOFF) the normal; a colour or texture coordinates may follow.
    const std::size_t need = with_normals ? 6 : 3;
    if (entries.size() < need)
      throw InputError(path, place, std::to_string(entries.size()) + " numbers, expected at least " + std::to_string(need));
    out.points.push_back({entries[0], entries[1], entries[2]});
    if (with_normals) out.normals.push_back({entries[3], entries[4], entries[5]});
  }
  for (long long f = 0; f < nf; ++f) {
    const std::string place = next_line("face", "faces", nf, f);
    // n, then n indices; a colour may follow.
    if (entries.empty() || !(entries[0] >= 0.0 && entries[0] == std::floor(entries[0]) &&
                             entries[0] <= double(entries.size() - 1)))
      throw InputError(path, place,
                       "announces " + (entries.empty() ? std::string("no") : number(entries[0])) +
                           " vertices, its line holds " + std::to_string(entries.empty() ? 0 : entries.size() - 1) +
                           " indices");
    out.polygons.emplace_back();
    for (std::size_t k = 1; k <= std::size_t(entries[0]); ++k) {
      if (!(entries[k] >= 0.0 && entries[k] < double(nv) && entries[k] == std::floor(entries[k])))
        throw InputError(path, place, "vertex index " + number(entries[k]) + " out of range");
      out.polygons.back().push_back(std::size_t(entries[k]));
    }
  }
  return out;
}

namespace {

// ---- PLY: a text header, then every element's items, ASCII or binary ----

struct PlyType {
  int bytes = 0;              // 0: not a PLY type
  bool integral = false;
  double lo = 0.0, hi = 0.0;  // the range of its values
};

PlyType ply_type(const std::string& t) {
  if (t == "char" || t == "int8") return {1, true, -128.0, 127.0};
  if (t == "uchar" || t == "uint8") return {1, true, 0.0, 255.0};
  if (t == "short" || t == "int16") return {2, true, -32768.0, 32767.0};
  if (t == "ushort" || t == "uint16") return {2, true, 0.0, 65535.0};
  if (t == "int" || t == "int32") return {4, true, -2147483648.0, 2147483647.0};
  if (t == "uint" || t == "uint32") return {4, true, 0.0, 4294967295.0};
  if (t == "float" || t == "float32")
    return {4, false, -double(std::numeric_limits<float>::max()), double(std::numeric_limits<float>::max())};
  if (t == "double" || t == "float64")
    return {8, false, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  return {};
}

struct PlyProperty {
  std::string name;
  PlyType type;        // a list's values
  bool list = false;
  PlyType count;       // a list's length
};

struct PlyElement {
  std::string name;
  std::size_t items = 0;
  std::vector<PlyProperty> properties;
};

// One binary value of type t at s[p], in the file's byte order.
double binary_value(const std::string& s, std::size_t p, const PlyType& t, bool big_endian) {
  unsigned char b[8];
  std::memcpy(b, s.data() + p, std::size_t(t.bytes));
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  if (big_endian == (first == 1))
    for (int i = 0; i < t.bytes / 2; ++i) std::swap(b[i], b[t.bytes - 1 - i]);
  auto as = [&](auto v) { std::memcpy(&v, b, sizeof v); return double(v); };
  if (!t.integral) return t.bytes == 4 ? as(float()) : as(double());
  const bool sign = t.lo < 0.0;
  if (t.bytes == 1) return sign ? as(std::int8_t()) : as(std::uint8_t());
  if (t.bytes == 2) return sign ? as(std::int16_t()) : as(std::uint16_t());
  return sign ? as(std::int32_t()) : as(std::uint32_t());
}

// One ASCII value: an integer type's token all digits (after a sign), a floating one's a finite
// decimal number; both within the type's range.
bool ascii_value(const std::string& t, const PlyType& type, double& v) {
  const char* b = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
  const char* e = t.data() + t.size();
  if (type.integral) {
    long long i = 0;
    const auto r = std::from_chars(b, e, i);
    v = double(i);
    if (r.ec != std::errc() || r.ptr != e) return false;
  } else {
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) return false;
  }
  return v >= type.lo && v <= type.hi;
}

int find_property(const PlyElement& el, std::initializer_list<const char*> names, bool list) {
  for (std::size_t k = 0; k < el.properties.size(); ++k)
    for (const char* n : names)
      if (el.properties[k].name == n && el.properties[k].list == list) return int(k);
  return -1;
}

}  // namespace

PolygonSoup read_ply(const std::string& path, const std::string& s) {
  // The header: "ply", then one keyword per line up to end_header.
  std::size_t p = 0;
  int format = -1;   // 0 ASCII, 1 binary little endian, 2 binary big endian
  std::vector<PlyElement> elements;
  bool ended = false;
  for (int line_no = 0; p < s.size() && !ended; ++line_no) {
    std::size_t e = s.find('\n', p);
    if (e == std::string::npos) e = s.size();
    std::istringstream line(s.substr(p, e - p));
    p = std::min(s.size(), e + 1);
    std::string keyword;
    line >> keyword;
    const std::string place = "header line " + std::to_string(line_no + 1);
    if (line_no == 0) {
      if (keyword != "ply") throw InputError(path, "", "not a PLY file (its first line is not 'ply')");
    } else if (keyword == "format") {
      std::string f;
      line >> f;
      format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -1;
      if (format < 0) throw InputError(path, place, "unknown format '" + f.substr(0, 40) + "'");
    } else if (keyword == "element") {
      std::string name, n;
      line >> name >> n;
      std::size_t items = 0;
      const auto r = std::from_chars(n.data(), n.data() + n.size(), items);
      if (n.empty() || r.ec != std::errc() || r.ptr != n.data() + n.size())
        throw InputError(path, place, "element " + name.substr(0, 40) + ": '" + n.substr(0, 40) + "' is not a count");
      elements.push_back({name, items, {}});
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(path, place, "a property before any element");
      std::string type, a, b, name;   // "property TYPE NAME" or "property list COUNT VALUE NAME"
      line >> type >> a >> b >> name;
      const PlyProperty prop = type == "list" ? PlyProperty{name, ply_type(b), true, ply_type(a)}
                                              : PlyProperty{a, ply_type(type), false, {}};
      if (!prop.type.bytes || (prop.list && !prop.count.bytes))
        throw InputError(path, place, "property '" + (type == "list" ? a + " " + b : type).substr(0, 40) +
                                          "' is not of a PLY type");
      elements.back().properties.push_back(prop);
    } else if (keyword == "end_header") {
      ended = true;
    } else if (!keyword.empty() && keyword != "comment" && keyword != "obj_info") {
      throw InputError(path, place, "unknown keyword '" + keyword.substr(0, 40) + "'");
    }
  }
  if (!ended) throw InputError(path, "header", "no end_header line");
  if (format < 0) throw InputError(path, "header", "no format line");

  // What a mesh needs: the vertices' coordinates and the faces' corners.
  int vertex = -1, face = -1;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const std::string& n = elements[e].name;
    int* which = n == "vertex" || n == "vertices" ? &vertex : n == "face" || n == "faces" ? &face : nullptr;
    if (!which) continue;
    if (*which >= 0) throw InputError(path, "element " + n, "given twice");
    *which = int(e);
  }
  if (vertex < 0) throw InputError(path, "header", "no vertex element");
  if (face < 0) throw InputError(path, "header", "no face element");
  const PlyElement& V = elements[std::size_t(vertex)];
  const int px = find_property(V, {"x"}, false), py = find_property(V, {"y"}, false), pz = find_property(V, {"z"}, false);
  if (px < 0 || py < 0 || pz < 0) throw InputError(path, "element " + V.name, "no x, y and z properties");
  const int nx = find_property(V, {"nx"}, false), ny = find_property(V, {"ny"}, false), nz = find_property(V, {"nz"}, false);
  const bool normals = nx >= 0 && ny >= 0 && nz >= 0;
  const PlyElement& F = elements[std::size_t(face)];
  const int corners = find_property(F, {"vertex_indices", "vertex_index"}, true);
  if (corners < 0 || !F.properties[std::size_t(corners)].type.integral)
    throw InputError(path, "element " + F.name, "no list of integers named vertex_indices");

  // Counts within what the body can hold, before anything is reserved: an item takes at least its
  // binary properties' bytes, or two bytes per ASCII value ("0 "), and one byte in all.
  const bool ascii = format == 0, big = format == 2;
  const std::size_t body = s.size() - p;
  for (const PlyElement& el : elements) {
    double least = 0.0;
    for (const PlyProperty& q : el.properties) least += ascii ? 2.0 : double(q.list ? q.count.bytes : q.type.bytes);
    if (double(el.items) * std::max(1.0, least) > double(body) + 1.0)
      throw InputError(path, "element " + el.name,
                       "the header announces " + std::to_string(el.items) + " items, more than the " +
                           std::to_string(body) + " bytes after it can hold");
  }

  // The body, value by value.
  std::size_t q = p;
  std::string token;
  const std::string* item_name = nullptr;
  std::size_t item = 0;
  auto place = [&] { return *item_name + " " + std::to_string(item); };
  auto read = [&](const PlyType& type) {
    double v = 0.0;
    if (ascii) {
      while (q < s.size() && space(s[q])) ++q;
      const std::size_t b = q;
      while (q < s.size() && !space(s[q])) ++q;
      if (q == b) throw InputError(path, place(), "the file ends before this item");
      token.assign(s, b, q - b);
      if (!ascii_value(token, type, v))
        throw InputError(path, place(), "'" + token.substr(0, 40) + "' is not a value of its property's type");
    } else {
      if (s.size() - q < std::size_t(type.bytes)) throw InputError(path, place(), "the file ends before this item");
      v = binary_value(s, q, type, big);
      q += std::size_t(type.bytes);
      if (!std::isfinite(v)) throw InputError(path, place(), "a value that is not finite");
    }
    return v;
  };
  PolygonSoup out;
  out.points.reserve(V.items);
  if (normals) out.normals.reserve(V.items);
  out.polygons.reserve(F.items);
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const PlyElement& el = elements[e];
    item_name = &el.name;
    for (item = 0; item < el.items; ++item) {
      std::array<double, 3> xyz{}, n{};
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& prop = el.properties[k];
        if (!prop.list) {
          const double v = read(prop.type);
          if (int(e) == vertex) {
            const int K = int(k);
            if (K == px) xyz[0] = v; else if (K == py) xyz[1] = v; else if (K == pz) xyz[2] = v;
            else if (K == nx) n[0] = v; else if (K == ny) n[1] = v; else if (K == nz) n[2] = v;
          }
          continue;
        }
        const double length = read(prop.count);
        const double room = ascii ? 0.5 * double(s.size() - q + 1) : double(s.size() - q) / prop.type.bytes;
        if (!(length >= 0.0 && length <= room))
          throw InputError(path, place(), "a list of " + number(length) + " values, more than the rest of the file holds");
        const bool kept = int(e) == face && int(k) == corners;
        if (kept) out.polygons.emplace_back();
        for (std::size_t j = 0; j < std::size_t(length); ++j) {
          const double v = read(prop.type);
          if (kept) {
            if (v < 0.0 || v >= double(V.items))
              throw InputError(path, place(), "vertex index " + number(v) + " out of range");
            out.polygons.back().push_back(std::size_t(v));
          }
        }
      }
      if (int(e) == vertex) {
        out.points.push_back(xyz);
        if (normals) out.normals.push_back(n);
      }
    }
  }
  return out;
}

}  // namespace xsr
