#include "xsr/io/shape_wkt.h"

#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include "xsr/core/error.h"
#include "xsr/core/types.h"
#include "xsr/io/text_io.h"

namespace xsr {
MultiPolygon2 parse_wkt(const std::string& text, const std::string& name) {
  std::size_t b = 0;
  while (b < text.size() && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  std::size_t end = text.size();   // bg::read_wkt rejects trailing whitespace, e.g. the last newline
  while (end > b && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  const std::string body = text.substr(b, end - b);
  std::size_t e = b;
  while (e < end && std::isalpha(static_cast<unsigned char>(text[e]))) ++e;
  std::string keyword = text.substr(b, e - b);
  for (char& c : keyword) c = char(std::toupper(static_cast<unsigned char>(c)));

  // Boost's reader lets empty coordinates through ("(,9 2", "1 2,,3 4", "3 4,)"): refuse them.
  char previous = 0;
  for (std::size_t i = e; i < end; ++i) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if ((c == ',' && (previous == '(' || previous == ',')) || (c == ')' && previous == ','))
      throw InputError(name, "", "malformed WKT: an empty coordinate at character " + std::to_string(i - b));
    previous = c;
  }

  MultiPolygon2 m;
  try {
    if (keyword == "POLYGON") {
      Polygon2 p;
      bg::read_wkt(body, p);
      m.push_back(std::move(p));
    } else if (keyword == "MULTIPOLYGON") {
      bg::read_wkt(body, m);
    } else {
      throw InputError(name, "", "expected a WKT POLYGON or MULTIPOLYGON, found '" +
                                     (keyword.empty() ? body.substr(0, 20) : keyword) + "'");
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& ex) {
    throw InputError(name, "", std::string("malformed WKT: ") + ex.what());
  }
  // Name the first point that is not finite or beyond what the validity check can handle.
  for (std::size_t p = 0; p < m.size(); ++p)
    for (std::size_t r = 0; r <= m[p].inners().size(); ++r) {
      const auto& ring = r == 0 ? m[p].outer() : m[p].inners()[r - 1];
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const double x = ring[i].x(), y = ring[i].y();
        const std::string where = "polygon " + std::to_string(p) + ", ring " + std::to_string(r) + ", point " + std::to_string(i);
        if (!std::isfinite(x) || !std::isfinite(y)) throw InputError(name, where, "the coordinates are not finite");
        if (!(std::abs(x) <= max_coordinate && std::abs(y) <= max_coordinate))
          throw InputError(name, where, "a coordinate exceeds the supported magnitude of 1e15");
      }
    }
  if (bg::num_points(m) == 0) throw InputError(name, "", "the shape is empty");
  try {
    bg::correct(m);
    std::string reason;
    if (!bg::is_valid(m, reason)) throw InputError(name, "", "invalid shape: " + reason);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& ex) {   // e.g. boost::numeric overflow in the robust predicates
    throw InputError(name, "", std::string("cannot validate the shape: ") + ex.what());
  }
  if (!(bg::area(m) > 0)) throw InputError(name, "", "the shape has no area");
  return m;
}

MultiPolygon2 read_wkt(const std::string& path) { return parse_wkt(detail::read_text(path), path); }

std::string to_wkt(const MultiPolygon2& m) {
  std::ostringstream ss;
  ss.precision(std::numeric_limits<double>::max_digits10);
  ss << bg::wkt(m);
  return ss.str();
}

void write_wkt(const std::string& path, const MultiPolygon2& m) { detail::write_text(path, to_wkt(m) + "\n"); }

}  // namespace xsr
