// Boost.Geometry types for 2D shapes and reconstructions: counter-clockwise outer rings,
// clockwise holes, closed rings (last point repeats the first), as WKT writes them.
#pragma once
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
