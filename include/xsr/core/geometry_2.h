// Boost.Geometry types for 2D shapes and reconstructions: counter-clockwise outer rings,
// clockwise holes, closed rings (last point repeats the first), as WKT writes them.
#pragma once
// Boost 1.74 rescales coordinates to 64-bit integers in its robust predicates, which overflows
// (undefined behaviour, found by fuzzing) on large inputs; later versions drop the rescaling by
// default. This is the only header of xsr that includes Boost.Geometry.
#ifndef BOOST_GEOMETRY_NO_ROBUSTNESS
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#endif
// Boost.Geometry 1.74 itself includes a header Boost has deprecated; its #pragma message is noise
// in every build.
#ifndef BOOST_ALLOW_DEPRECATED_HEADERS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

namespace xsr {
namespace bg = boost::geometry;
using Point2 = bg::model::d2::point_xy<double>;
using Polygon2 = bg::model::polygon<Point2, false, true>;
using MultiPolygon2 = bg::model::multi_polygon<Polygon2>;
using Segment2 = bg::model::segment<Point2>;
}  // namespace xsr
