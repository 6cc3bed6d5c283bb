#include "reconplan/proxy/cityjson_reader.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/scene/polygon_triangulation.h"
#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

using nlohmann::json;

/// The string member `key` of `j`, or "" where j is not an object or the member is missing or not
/// a string (json::value() throws on both; found by fuzz_cityjson: a CityObject that was a number).
std::string string_member(const json& j, const char* key) {
  if (!j.is_object()) return "";
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string lod_text(const json& geometry) {
  const auto it = geometry.find("lod");
  if (it == geometry.end()) return "";
  if (it->is_string()) return it->get<std::string>();
  if (it->is_number()) {
    std::ostringstream s;
    s << it->get<double>();
    return s.str();
  }
  return "";
}

double lod_value(const std::string& lod) {
  try {
    return std::stod(lod);
  } catch (const std::exception&) {
    return -1.0;
  }
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

class Reader {
 public:
  Reader(const std::filesystem::path& path, const CityJsonOptions& options) : path_(path), options_(options) {}

  CityModel read() {
    const json doc = parse();
    model_.version = string_member(doc, "version");
    if (model_.version.empty() || !(model_.version.rfind("1.", 0) == 0 || model_.version.rfind("2.", 0) == 0))
      fail("unsupported CityJSON version '" + model_.version + "' (1.0, 1.1 and 2.0 are supported)");
    read_reference_system(doc);
    read_vertices(doc);
    read_templates(doc);
    const auto objects = doc.find("CityObjects");
    if (objects == doc.end() || !objects->is_object()) fail("no 'CityObjects'");
    select_geometries(*objects);
    for (const Selected& s : selected_) {
      const std::size_t before = triangles_.size();
      triangulate_geometry(*s.geometry, *s.id);
      triangle_types_.resize(triangles_.size(), s.type);
      record_base(before);
    }
    if (triangles_.empty()) fail("the buildings have no usable surfaces (all polygons degenerate)");
    if (model_.skipped_surfaces)
      spdlog::warn("{}: skipped {} degenerate or untriangulable polygons", path_.string(), model_.skipped_surfaces);
    if (model_.skipped_geometries)
      spdlog::warn("{}: skipped {} geometries without surfaces (MultiPoint, MultiLineString, unknown types); the "
                   "objects they describe are not obstacles of the plan",
                   path_.string(), model_.skipped_geometries);
    build_mesh();
    if (std::find(model_.target_triangles.begin(), model_.target_triangles.end(), 1) == model_.target_triangles.end())
      fail("the objects of the target types (proxy.targets = " + join(options_.targets) +
           ") have no usable surfaces (all polygons degenerate)");
    log_types();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_.string() + ": " + message);
  }

  json parse() const {
    std::error_code ec;
    if (std::filesystem::is_directory(path_, ec)) fail("is a directory, not a CityJSON file (name the .json file)");
    std::ifstream in(path_);
    if (!in) fail("cannot open the CityJSON file");
    // CityJSON Text Sequences (CityJSONSeq, .city.jsonl: 3DBAG, cjio export jsonl) hold a CityJSON
    // header on the first line and one CityJSONFeature per line after it; a CityJSON file is one
    // document, usually over many lines.
    std::string first_line;
    std::getline(in, first_line);
    json header = json::parse(first_line, nullptr, /*allow_exceptions=*/false);
    if (!header.is_discarded()) {  // the first line is a whole document: minified CityJSON, or a sequence
      if (!header.is_object() || string_member(header, "type") != "CityJSON")
        fail("not a CityJSON file (the top-level \"type\" must be \"CityJSON\")");
      return has_more_text(in) ? read_sequence(std::move(header), in) : header;
    }
    in.clear();
    in.seekg(0);
    json doc;
    try {
      doc = json::parse(in);
    } catch (const json::exception& e) {  // parse_error, or out_of_range for a number beyond double
      fail(std::string("invalid JSON: ") + e.what());
    }
    if (!doc.is_object() || string_member(doc, "type") != "CityJSON")
      fail("not a CityJSON file (the top-level \"type\" must be \"CityJSON\")");
    return doc;
  }

  static bool has_more_text(std::istream& in) {
    for (int c = in.peek(); c != std::char_traits<char>::eof(); c = in.peek()) {
      if (!std::isspace(c)) return true;
      in.get();
    }
    return false;
  }

  /// A CityJSONSeq as one CityJSON document: each feature's objects join CityObjects and its
  /// vertices join the header's (the header's transform applies to all), its boundary indices
  /// shifted by the vertices before it.
  json read_sequence(json doc, std::istream& in) const {
    json& objects = doc["CityObjects"];
    json& vertices = doc["vertices"];
    if (objects.is_null()) objects = json::object();
    if (vertices.is_null()) vertices = json::array();
    if (!objects.is_object() || !vertices.is_array())
      fail("line 1: the CityJSONSeq header's 'CityObjects' must be an object and its 'vertices' an array");
    std::string line;
    for (std::size_t number = 2; std::getline(in, line); ++number) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const std::string where = "line " + std::to_string(number) + ": ";
      json feature;
      try {
        feature = json::parse(line);
      } catch (const json::exception& e) {
        fail(where + "invalid JSON in the CityJSONSeq (one CityJSONFeature per line): " + e.what());
      }
      const auto feature_objects = feature.is_object() ? feature.find("CityObjects") : feature.end();
      const auto feature_vertices = feature.is_object() ? feature.find("vertices") : feature.end();
      if (string_member(feature, "type") != "CityJSONFeature" || feature_objects == feature.end() ||
          !feature_objects->is_object() || feature_vertices == feature.end() || !feature_vertices->is_array())
        fail(where + "not a CityJSONFeature (a \"type\": \"CityJSONFeature\" object with 'CityObjects' and "
             "'vertices')");
      const std::uint64_t shift = vertices.size(), count = feature_vertices->size();
      for (auto& [id, object] : feature_objects->items()) {
        if (objects.contains(id)) fail(where + "city object '" + id + "' is in two features");
        if (object.is_object()) {
          if (const auto geometries = object.find("geometry"); geometries != object.end() && geometries->is_array())
            for (json& geometry : *geometries)
              if (geometry.is_object() && geometry.contains("boundaries"))
                shift_indices(geometry["boundaries"], shift, count, where + "object " + id);
        }
        objects[id] = std::move(object);
      }
      for (json& v : *feature_vertices) vertices.push_back(std::move(v));
    }
    return doc;
  }

  /// Adds `shift` to every vertex index of a feature's boundary array; an index must name one of
  /// the feature's own `count` vertices (anything that is not a non-negative integer is left for
  /// the index check to report).
  void shift_indices(json& boundaries, std::uint64_t shift, std::uint64_t count, const std::string& where) const {
    if (boundaries.is_array()) {
      for (json& b : boundaries) shift_indices(b, shift, count, where);
    } else if (boundaries.is_number_unsigned()) {
      const std::uint64_t index = boundaries.get<std::uint64_t>();
      if (index >= count)
        fail(where + ": vertex index " + std::to_string(index) + " out of range (the feature has " +
             std::to_string(count) + " vertices; a CityJSONFeature numbers its own vertices from 0)");
      boundaries = index + shift;
    }
  }

  /// A vertex of the file or of its templates: an array of three numbers (`what` names it).
  Vec3d three_numbers(const json& v, const std::string& what) const {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      fail(what + " is not an array of three numbers");
    return Vec3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }

  void read_reference_system(const json& doc) {
    const auto metadata = doc.find("metadata");
    if (metadata == doc.end() || !metadata->is_object()) return;
    const auto rs = metadata->find("referenceSystem");
    if (rs == metadata->end() || !rs->is_string()) return;
    model_.georeference.crs_name = rs->get<std::string>();
    model_.georeference.epsg = parse_epsg_code(model_.georeference.crs_name);
  }

  void read_vertices(const json& doc) {
    Vec3d scale = Vec3d::Ones(), translate = Vec3d::Zero();
    if (const auto t = doc.find("transform"); t != doc.end()) {
      try {
        for (int k = 0; k < 3; ++k) {
          scale[k] = t->at("scale").at(k).get<double>();
          translate[k] = t->at("translate").at(k).get<double>();
        }
      } catch (const json::exception&) {
        fail("'transform' needs 'scale' and 'translate' arrays of three numbers");
      }
    }
    const auto vertices = doc.find("vertices");
    if (vertices == doc.end() || !vertices->is_array()) fail("no 'vertices' array");
    vertices_.reserve(vertices->size());
    for (std::size_t k = 0; k < vertices->size(); ++k) {
      const Vec3d p = three_numbers((*vertices)[k], "vertex " + std::to_string(k)).cwiseProduct(scale) + translate;
      if (!p.allFinite()) fail("vertex " + std::to_string(k) + " is not finite");
      vertices_.push_back(p);
    }
    file_vertices_ = vertices_.size();
  }

  /// `geometry-templates` (trees, street furniture, ... placed by GeometryInstance): the template
  /// geometries and their vertices, which are real coordinates relative to the template's origin
  /// (the file's `transform` does not apply to them).
  void read_templates(const json& doc) {
    const auto section = doc.find("geometry-templates");
    if (section == doc.end()) return;
    const auto templates = section->is_object() ? section->find("templates") : section->end();
    const auto vertices = section->is_object() ? section->find("vertices-templates") : section->end();
    if (!section->is_object() || templates == section->end() || !templates->is_array() ||
        vertices == section->end() || !vertices->is_array())
      fail("'geometry-templates' needs a 'templates' array and a 'vertices-templates' array");
    templates_ = &*templates;
    template_vertices_.reserve(vertices->size());
    for (std::size_t k = 0; k < vertices->size(); ++k) {
      const Vec3d p = three_numbers((*vertices)[k], "template vertex " + std::to_string(k));
      if (!p.allFinite()) fail("template vertex " + std::to_string(k) + " is not finite");
      template_vertices_.push_back(p);
    }
  }

  /// The template a GeometryInstance names, or nullptr where the index is not a valid one.
  const json* instance_template(const json& instance) const {
    const auto index = instance.find("template");
    if (!templates_ || index == instance.end() || !index->is_number_unsigned() ||
        index->get<std::uint64_t>() >= templates_->size())
      return nullptr;
    return &(*templates_)[static_cast<std::size_t>(index->get<std::uint64_t>())];
  }

  /// The LoD of a geometry; an instance has its template's.
  std::string geometry_lod(const json& geometry) const {
    if (string_member(geometry, "type") == "GeometryInstance") {
      const json* t = instance_template(geometry);
      return t && t->is_object() ? lod_text(*t) : "";
    }
    return lod_text(geometry);
  }

  bool is_target(std::size_t type) const { return is_target_type(type_names_[type], options_.targets); }

  std::size_t type_index(const std::string& type) {
    const auto it = std::find(type_names_.begin(), type_names_.end(), type);
    if (it != type_names_.end()) return static_cast<std::size_t>(it - type_names_.begin());
    type_names_.push_back(type);
    return type_names_.size() - 1;
  }

  /// Every object with geometry is selected (all are obstacles); of each its chosen LoD.
  void select_geometries(const json& objects) {
    std::set<std::string> lods;
    std::map<std::string, std::size_t> types_present;
    std::size_t targets = 0;
    for (const auto& [id, object] : objects.items()) {
      const std::string type = string_member(object, "type");
      ++types_present[type];
      const bool target = is_target_type(type, options_.targets);
      targets += target;
      const auto geometries = object.find("geometry");
      if (geometries == object.end() || !geometries->is_array()) continue;
      const json* chosen = nullptr;
      for (const json& g : *geometries) {
        const std::string lod = geometry_lod(g);
        if (!lod.empty() && target) lods.insert(lod);
        if (!options_.lod.empty() && target) {
          if (lod == options_.lod && !chosen) chosen = &g;
        } else if (!chosen || lod_value(lod) > lod_value(geometry_lod(*chosen))) {
          // Obstacles that are not targets take their highest LoD whatever proxy.lod asks.
          chosen = &g;
        }
      }
      if (chosen) selected_.push_back({chosen, &id, type_index(type)});
    }
    model_.lods_available.assign(lods.begin(), lods.end());
    if (targets == 0) {
      std::string present;
      for (const auto& [type, n] : types_present) present += (present.empty() ? "" : ", ") + type + " " + std::to_string(n);
      fail("the model has no buildings (no city object of a type in proxy.targets = " + join(options_.targets) +
           "; present: " + (present.empty() ? "none" : present) + "); set proxy.targets to the types to survey");
    }
    const bool any_target =
        std::any_of(selected_.begin(), selected_.end(), [&](const Selected& s) { return is_target(s.type); });
    if (!any_target) {
      std::string available;
      for (const auto& l : model_.lods_available) available += (available.empty() ? "" : ", ") + l;
      if (!options_.lod.empty())
        fail("no building has geometry at LoD " + options_.lod + " (available: " +
             (available.empty() ? "none" : available) + "); set proxy.lod to one of them or leave it empty");
      fail("the buildings have no geometry");
    }
    std::set<std::string> used;
    for (const auto& s : selected_)
      if (is_target(s.type)) used.insert(*s.id);
    model_.buildings = used.size();
    for (const auto& s : selected_) {
      ++model_.objects_by_type[type_names_[s.type]];
      // Every selected type has a triangle count, 0 where all its polygons were degenerate (found
      // by fuzz_cityjson: log_types() then threw std::out_of_range from map::at).
      model_.triangles_by_type.try_emplace(type_names_[s.type], 0);
    }
    model_.has_terrain = model_.objects_by_type.count("TINRelief") > 0;
  }

  /// The lowest vertex of the object's triangles from `first` on, at its footprint's centre: where
  /// the object stands on the ground (terrain itself is the ground, not a base).
  void record_base(std::size_t first) {
    if (first == triangles_.size() || type_names_[triangle_types_[first]] == "TINRelief") return;
    Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t t = first; t < triangles_.size(); ++t)
      for (int k : triangles_[t]) {
        lo = lo.cwiseMin(vertices_[k]);
        hi = hi.cwiseMax(vertices_[k]);
      }
    bases_.push_back({0.5 * (lo + hi).head<2>(), lo.z()});
    if (is_target(triangle_types_[first])) footprints_.emplace_back(lo.head<2>(), hi.head<2>());
  }

  void log_types() const {
    for (const auto& [type, n] : model_.objects_by_type)
      spdlog::info("{}: {} {} object(s), {} triangles{}", path_.string(), n, type, model_.triangles_by_type.at(type),
                   is_target_type(type, options_.targets) ? " (sampled)" : " (obstacle only)");
  }

  /// Where an instance puts its template: each template vertex v at reference + (M · [v, 1]).xyz,
  /// appended to vertices_ the first time a surface uses it.
  struct Placement {
    Eigen::Matrix4d matrix;
    Vec3d reference;
    std::unordered_map<std::size_t, int> placed;  ///< template vertex → index into vertices_
  };

  /// A non-negative JSON integer below `count` (nlohmann parses those as unsigned; negative ones
  /// and floats are not): converting a float such as 2e67 would be undefined behaviour.
  static bool index_below(const json& index, std::size_t count) {
    return index.is_number_unsigned() && index.get<std::uint64_t>() < count;
  }

  void triangulate_geometry(const json& geometry, const std::string& id) {
    std::string type = string_member(geometry, "type");
    const json* shape = &geometry;
    std::optional<Placement> placement;
    if (type == "GeometryInstance") {
      placement = instance_placement(geometry, id);
      shape = instance_template(geometry);
      type = string_member(*shape, "type");
    }
    const auto boundaries = shape->find("boundaries");
    if (boundaries == shape->end()) {
      ++model_.skipped_geometries;
      return;
    }
    Placement* place = placement ? &*placement : nullptr;
    try {
      if (type == "MultiSurface" || type == "CompositeSurface") {
        for (const json& surface : *boundaries) triangulate_surface(surface, id, place);
      } else if (type == "Solid") {
        for (const json& shell : *boundaries)
          for (const json& surface : shell) triangulate_surface(surface, id, place);
      } else if (type == "MultiSolid" || type == "CompositeSolid") {
        for (const json& solid : *boundaries)
          for (const json& shell : solid)
            for (const json& surface : shell) triangulate_surface(surface, id, place);
      } else {
        ++model_.skipped_geometries;  // MultiPoint, MultiLineString, unknown types
        spdlog::debug("{}: object {}: geometry type '{}' skipped", path_.string(), id, type);
      }
    } catch (const json::exception& e) {
      fail("object " + id + ": malformed '" + type + "' boundaries (" + e.what() + ")");
    }
  }

  /// The placement of a GeometryInstance: its template index, its one reference point (a vertex of
  /// the file) and its 4 × 4 row-major affine transformation matrix, each checked.
  Placement instance_placement(const json& instance, const std::string& id) const {
    const std::string where = "object " + id + ": GeometryInstance ";
    if (!instance_template(instance))
      fail(where + "needs 'template', the index of one of the " +
           std::to_string(templates_ ? templates_->size() : 0) + " geometries in 'geometry-templates'");
    const auto reference = instance.find("boundaries");
    if (reference == instance.end() || !reference->is_array() || reference->size() != 1 ||
        !index_below((*reference)[0], file_vertices_))
      fail(where + "needs 'boundaries' holding one vertex index (its reference point) below " +
           std::to_string(file_vertices_));
    const auto m = instance.find("transformationMatrix");
    if (m == instance.end() || !m->is_array() || m->size() != 16 ||
        !std::all_of(m->begin(), m->end(), [](const json& x) { return x.is_number(); }))
      fail(where + "needs 'transformationMatrix', an array of 16 numbers (a 4 x 4 matrix, row by row)");
    Placement p;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) p.matrix(r, c) = (*m)[static_cast<std::size_t>(4 * r + c)].get<double>();
    if (!p.matrix.allFinite() || p.matrix.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
      fail(where + "'transformationMatrix' is not an affine transformation (its last row must be 0 0 0 1)");
    p.reference = vertices_[static_cast<std::size_t>((*reference)[0].get<std::uint64_t>())];
    return p;
  }

  /// The index into vertices_ of one boundary index: a vertex of the file, or a template vertex
  /// placed by `place`.
  int vertex_of(const json& index, const std::string& id, Placement* place) {
    const std::size_t count = place ? template_vertices_.size() : file_vertices_;
    if (!index_below(index, count))
      fail("object " + id + ": " + (place ? "template " : "") + "vertex index " + index.dump() + " out of range (" +
           std::to_string(count) + (place ? " template" : "") +
           " vertices; CityJSON boundaries hold integer indices)");
    const auto k = static_cast<std::size_t>(index.get<std::uint64_t>());
    if (!place) return static_cast<int>(k);
    const auto [it, inserted] = place->placed.try_emplace(k, static_cast<int>(vertices_.size()));
    if (inserted) {
      const Vec3d p = place->reference + (place->matrix * template_vertices_[k].homogeneous()).head<3>();
      if (!p.allFinite()) fail("object " + id + ": a placed template vertex is not finite");
      vertices_.push_back(p);
    }
    return it->second;
  }

  /// One polygon: rings of vertex indices, the first the outer one.
  void triangulate_surface(const json& surface, const std::string& id, Placement* place) {
    std::vector<std::vector<int>> rings;
    for (const json& ring : surface) {
      std::vector<int> r;
      for (const json& index : ring) {
        const int k = vertex_of(index, id, place);
        if (r.empty() || vertices_[r.back()] != vertices_[k]) r.push_back(k);
      }
      while (r.size() > 1 && vertices_[r.front()] == vertices_[r.back()]) r.pop_back();
      rings.push_back(std::move(r));
    }
    if (rings.empty() || rings[0].size() < 3) {
      ++model_.skipped_surfaces;
      return;
    }
    // Plane of the outer ring, relative to its first vertex (precision with CRS coordinates).
    const Vec3d base = vertices_[rings[0][0]];
    Vec3d n = Vec3d::Zero();
    for (std::size_t k = 0; k < rings[0].size(); ++k)
      n += (vertices_[rings[0][k]] - base).cross(vertices_[rings[0][(k + 1) % rings[0].size()]] - base);
    if (n.norm() < 1e-10) {
      ++model_.skipped_surfaces;
      return;
    }
    n.normalize();
    const Vec3d axis = std::abs(n.x()) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY();
    const Vec3d u = axis.cross(n).normalized(), v = n.cross(u);
    auto project = [&](const std::vector<int>& ring) {
      std::vector<Vec2d> flat;
      for (int k : ring) flat.emplace_back((vertices_[k] - base).dot(u), (vertices_[k] - base).dot(v));
      return flat;
    };
    std::vector<int> all = rings[0];
    std::vector<std::vector<Vec2d>> holes;
    for (std::size_t r = 1; r < rings.size(); ++r)
      if (rings[r].size() >= 3) {
        holes.push_back(project(rings[r]));
        all.insert(all.end(), rings[r].begin(), rings[r].end());
      }
    std::vector<std::array<int, 3>> triangles;
    try {
      triangles = scene::triangulate_polygon(project(rings[0]), holes);
    } catch (const Error&) {
      try {  // a broken hole should not lose the whole wall or roof
        triangles = scene::triangulate_polygon(project(rings[0]));
      } catch (const Error&) {
        ++model_.skipped_surfaces;
        return;
      }
    }
    ++model_.surfaces;
    for (const auto& t : triangles) triangles_.push_back({all[t[0]], all[t[1]], all[t[2]]});
  }

  void build_mesh() {
    // Compact to the vertices used, in local coordinates around a rounded origin.
    std::map<int, int> remap;
    Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& t : triangles_)
      for (int k : t) {
        lo = lo.cwiseMin(vertices_[k]);
        hi = hi.cwiseMax(vertices_[k]);
      }
    model_.georeference.origin = local_origin_for(lo, hi);
    model_.ground_z = lo.z();
    TriangleMesh& mesh = model_.mesh;
    for (const Eigen::AlignedBox2d& f : footprints_)
      model_.target_footprints.emplace_back(f.min() - model_.georeference.origin.head<2>(),
                                            f.max() - model_.georeference.origin.head<2>());
    for (const GroundPoint& b : bases_)
      model_.object_bases.push_back({b.xy - model_.georeference.origin.head<2>(), b.z - model_.georeference.origin.z()});
    for (std::size_t i = 0; i < triangles_.size(); ++i) {
      const auto& t = triangles_[i];
      Vec3i tri;
      for (int c = 0; c < 3; ++c) {
        auto [it, inserted] = remap.try_emplace(t[c], static_cast<int>(mesh.vertices.size()));
        if (inserted) mesh.vertices.push_back((vertices_[t[c]] - model_.georeference.origin).cast<float>());
        tri[c] = it->second;
      }
      if (tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2]) {
        if (type_names_[triangle_types_[i]] == "TINRelief") model_.terrain_triangles.push_back(mesh.triangles.size());
        mesh.triangles.push_back(tri);
        model_.target_triangles.push_back(is_target(triangle_types_[i]) ? 1 : 0);
        ++model_.triangles_by_type[type_names_[triangle_types_[i]]];
      }
    }
    if (options_.ground_plane) {
      const double m = options_.ground_margin_m;
      const Vec3d o = model_.georeference.origin;
      const int base = static_cast<int>(mesh.vertices.size());
      for (const Vec2d& c : {Vec2d(lo.x() - m, lo.y() - m), Vec2d(hi.x() + m, lo.y() - m), Vec2d(hi.x() + m, hi.y() + m),
                             Vec2d(lo.x() - m, hi.y() + m)})
        mesh.vertices.emplace_back(static_cast<float>(c.x() - o.x()), static_cast<float>(c.y() - o.y()),
                                   static_cast<float>(lo.z() - o.z()));
      mesh.triangles.emplace_back(base, base + 1, base + 2);
      mesh.triangles.emplace_back(base, base + 2, base + 3);
      const std::uint8_t target = is_target_type("ground", options_.targets) ? 1 : 0;
      model_.target_triangles.insert(model_.target_triangles.end(), 2, target);
      model_.triangles_by_type["ground"] += 2;
      ++model_.objects_by_type["ground"];
    }
  }

  std::filesystem::path path_;
  CityJsonOptions options_;
  CityModel model_;
  std::vector<Vec3d> vertices_;  ///< the file's vertices (CRS), then the template vertices instances placed
  std::size_t file_vertices_ = 0;
  const json* templates_ = nullptr;    ///< geometry-templates.templates, if the file has them
  std::vector<Vec3d> template_vertices_;  ///< geometry-templates.vertices-templates
  struct Selected {
    const json* geometry;
    const std::string* id;
    std::size_t type;  ///< index into type_names_
  };
  std::vector<Selected> selected_;
  std::vector<std::string> type_names_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<std::size_t> triangle_types_;  ///< per entry of triangles_
  std::vector<GroundPoint> bases_;           ///< CRS coordinates
  std::vector<Eigen::AlignedBox2d> footprints_;  ///< of target objects, CRS coordinates
};

}  // namespace

bool is_target_type(const std::string& type, const std::vector<std::string>& targets) {
  for (const std::string& t : targets)
    if (t == "all" || (!t.empty() && type.rfind(t, 0) == 0)) return true;
  return false;
}

CityModel read_cityjson(const std::filesystem::path& path, const CityJsonOptions& options) {
  return Reader(path, options).read();
}

}  // namespace reconplan::proxy
