// 2D shapes as WKT POLYGON / MULTIPOLYGON text (the reference shapes of `xsr slice` and
// `xsr eval`, and the 2D reconstruction output).
#pragma once
#include <string>
#include "xsr/core/geometry_2.h"

namespace xsr {

// Reads a POLYGON or MULTIPOLYGON. Ring orientation and closure are corrected (bg::correct)
// before validation. Throws InputError(path, "", problem) for an unreadable file, malformed
// WKT, another geometry type, non-finite coordinates, an empty shape, or an invalid one
// (bg::is_valid's reason is quoted).
MultiPolygon2 read_wkt(const std::string& path);
// The same from a string; `name` stands for the file name in error messages.
MultiPolygon2 parse_wkt(const std::string& text, const std::string& name);
// MULTIPOLYGON text, with enough digits that the coordinates read back bit for bit.
std::string to_wkt(const MultiPolygon2& m);
// Writes to_wkt(m) and a newline to path; throws std::runtime_error when it cannot.
void write_wkt(const std::string& path, const MultiPolygon2& m);

}  // namespace xsr
