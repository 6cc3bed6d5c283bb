#include "reconplan/proxy/geofence.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

double segment_distance(const Vec2d& a, const Vec2d& b, const Vec2d& p) {
  const Vec2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double boundary_distance(const Geofence::Polygon& poly, const Vec2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < poly.size(); ++k) d = std::min(d, segment_distance(poly[k], poly[(k + 1) % poly.size()], p));
  return d;
}

double cross(const Vec2d& a, const Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Closed segments a-b and c-d share a point (touching counts: conservative).
bool segments_touch(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Vec2d& s, const Vec2d& e, const Vec2d& q, double o) {
    return o == 0 && q.x() >= std::min(s.x(), e.x()) && q.x() <= std::max(s.x(), e.x()) &&
           q.y() >= std::min(s.y(), e.y()) && q.y() <= std::max(s.y(), e.y());
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

bool crosses_boundary(const Geofence::Polygon& poly, const Vec2d& a, const Vec2d& b) {
  for (std::size_t k = 0; k < poly.size(); ++k)
    if (segments_touch(a, b, poly[k], poly[(k + 1) % poly.size()])) return true;
  return false;
}

}  // namespace

bool inside_polygon(const std::vector<Vec2d>& poly, const Vec2d& p) {
  bool in = false;
  for (std::size_t k = 0, m = poly.size() - 1; k < poly.size(); m = k++) {
    const Vec2d& a = poly[k];
    const Vec2d& b = poly[m];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

bool Geofence::allows(const Vec2d& p) const {
  for (const auto& poly : exclude)
    if (inside_polygon(poly, p)) return false;
  if (include.empty()) return true;
  return std::any_of(include.begin(), include.end(), [&](const Polygon& poly) { return inside_polygon(poly, p); });
}

double Geofence::clearance(const Vec2d& p) const {
  double allowed = std::numeric_limits<double>::infinity();
  for (const auto& poly : exclude) {
    const double d = boundary_distance(poly, p);
    if (inside_polygon(poly, p)) return -d;
    allowed = std::min(allowed, d);
  }
  if (include.empty()) return allowed;
  double best_inside = -std::numeric_limits<double>::infinity(), nearest_outside = std::numeric_limits<double>::infinity();
  for (const auto& poly : include) {
    const double d = boundary_distance(poly, p);
    if (inside_polygon(poly, p)) best_inside = std::max(best_inside, d);
    else nearest_outside = std::min(nearest_outside, d);
  }
  if (best_inside < 0) return -nearest_outside;
  return std::min(allowed, best_inside);
}

bool Geofence::allows_segment(const Vec2d& a, const Vec2d& b) const {
  if (!allows(a) || !allows(b)) return false;
  for (const auto& poly : exclude)
    if (crosses_boundary(poly, a, b)) return false;
  if (include.empty()) return true;
  return std::any_of(include.begin(), include.end(), [&](const Polygon& poly) {
    return inside_polygon(poly, a) && inside_polygon(poly, b) && !crosses_boundary(poly, a, b);
  });
}

Geofence read_geofence(const std::filesystem::path& path, const Georeference& georeference) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(name + ": is a directory, not a geofence file");
  std::ifstream in(path);
  if (!in) throw InputError(name + ": cannot open the geofence file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e400
    throw InputError(name + ": invalid JSON: " + e.what());
  }
  // Every access below is checked first (the const operator[] of nlohmann::json is undefined
  // behaviour on a missing key), so each wrong shape gets an error naming the feature.
  const auto features = doc.is_object() ? doc.find("features") : doc.end();
  if (!doc.is_object() || doc.value("type", nlohmann::json()) != "FeatureCollection" || features == doc.end() ||
      !features->is_array())
    throw InputError(name + ": a geofence file must be a GeoJSON FeatureCollection with a \"features\" array");
  Geofence fence;
  std::size_t index = 0;
  for (const auto& feature : *features) {
    const std::string where = name + ": feature " + std::to_string(index++);
    if (!feature.is_object()) throw InputError(where + ": expected a GeoJSON Feature (an object)");
    const auto properties = feature.find("properties");
    const nlohmann::json kind =
        properties != feature.end() && properties->is_object() ? properties->value("kind", nlohmann::json()) : nullptr;
    if (kind != "include" && kind != "exclude")
      throw InputError(where + ": property \"kind\" must be \"include\" or \"exclude\"");
    const bool include = kind == "include";
    const auto geometry = feature.find("geometry");
    const nlohmann::json type =
        geometry != feature.end() && geometry->is_object() ? geometry->value("type", nlohmann::json()) : nullptr;
    if (type != "Polygon" && type != "MultiPolygon")
      throw InputError(where + ": geometry must be a Polygon or MultiPolygon, got " + type.dump());
    const auto coordinates = geometry->find("coordinates");
    if (coordinates == geometry->end() || !coordinates->is_array())
      throw InputError(where + ": the " + type.get<std::string>() + " has no \"coordinates\" array");
    std::vector<const nlohmann::json*> polygons;
    if (type == "Polygon") polygons.push_back(&*coordinates);
    else for (const auto& p : *coordinates) polygons.push_back(&p);
    for (const nlohmann::json* polygon : polygons) {
      if (!polygon->is_array() || polygon->empty())
        throw InputError(where + ": a polygon must be a non-empty array of rings");
      for (std::size_t r = 0; r < polygon->size(); ++r) {
        const nlohmann::json& positions = (*polygon)[r];
        if (!positions.is_array()) throw InputError(where + ": a ring must be an array of [x, y] positions");
        Geofence::Polygon ring;
        for (const auto& c : positions) {
          if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number())
            throw InputError(where + ": coordinates must be [x, y] numbers");
          ring.push_back(Vec2d(c[0].get<double>(), c[1].get<double>()) - georeference.origin.head<2>());
        }
        if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
        if (ring.size() < 3) throw InputError(where + ": a ring needs at least three distinct points");
        if (r == 0) (include ? fence.include : fence.exclude).push_back(std::move(ring));
        else if (include) fence.exclude.push_back(std::move(ring));
        // Holes of an exclusion polygon are ignored: staying out of them too is conservative.
      }
    }
  }
  return fence;
}

}  // namespace reconplan::proxy
