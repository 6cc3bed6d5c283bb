// CityJSON: with and without `transform`, LoD selection, holes, reference systems, the two real
// samples in tests/data/cityjson, and models without buildings.
#include <algorithm>
#include <iomanip>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "reconplan/proxy/cityjson_reader.h"
#include "reconplan/proxy/proxy_builder.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

// A 10 × 10 × h box as a Solid (outward rings), vertices 0-7.
std::string box_boundaries(int base) {
  auto v = [&](int k) { return std::to_string(base + k); };
  return "[[[[" + v(0) + "," + v(3) + "," + v(2) + "," + v(1) + "]],[[" + v(4) + "," + v(5) + "," + v(6) + "," + v(7) +
         "]],[[" + v(0) + "," + v(1) + "," + v(5) + "," + v(4) + "]],[[" + v(1) + "," + v(2) + "," + v(6) + "," + v(5) +
         "]],[[" + v(2) + "," + v(3) + "," + v(7) + "," + v(6) + "]],[[" + v(3) + "," + v(0) + "," + v(4) + "," + v(7) +
         "]]]]";
}

std::string box_vertices(double x, double y, double h, double scale = 1.0) {
  // A stream, not chained std::string operator+ (GCC 12 warns falsely on those, -Wrestrict).
  std::ostringstream s;
  s << std::fixed << std::setprecision(6);
  const double xs[4] = {x, x + 10, x + 10, x}, ys[4] = {y, y, y + 10, y + 10};
  for (int level = 0; level < 2; ++level)
    for (int k = 0; k < 4; ++k)
      s << (level || k ? "," : "") << "[" << xs[k] / scale << "," << ys[k] / scale << "," << (level ? h : 0.0) / scale
        << "]";
  return s.str();
}

std::string box_model(bool with_transform) {
  // The same box at CRS (155000, 463000): plain coordinates, or integers with scale 0.01 and a translation.
  const std::string vertices = with_transform ? "[[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],[0,0,600],[1000,0,600],[1000,1000,600],[0,1000,600]]"
                                              : "[" + box_vertices(155000, 463000, 6) + "]";
  const std::string transform = with_transform ? R"("transform": {"scale": [0.01, 0.01, 0.01], "translate": [155000, 463000, 0]},)" : "";
  return R"({"type": "CityJSON", "version": ")" + std::string(with_transform ? "2.0" : "1.1") + R"(", )" + transform +
         R"("metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/7415"},
            "CityObjects": {"b1": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries": )" +
         box_boundaries(0) + R"(}]}}, "vertices": )" + vertices + "}";
}

TEST(CityJson, ReadsModelsWithAndWithoutTransformAlike) {
  testing::ScratchDir dir;
  for (bool with_transform : {false, true}) {
    const CityModel m = read_cityjson(dir.write("box.json", box_model(with_transform)));
    EXPECT_EQ(m.buildings, 1u);
    EXPECT_EQ(m.georeference.epsg, 7415);
    EXPECT_EQ(m.georeference.crs_name, "https://www.opengis.net/def/crs/EPSG/0/7415");
    EXPECT_EQ(m.mesh.num_triangles(), 12u + 2u);  // box + ground plane
    const Box3f box = bounding_box(m.mesh);
    // The box spans CRS 155000-155010 × 463000-463010; the ground plane 10 m more each side.
    EXPECT_NEAR(box.min().x() + m.georeference.origin.x(), 154990.0, 1e-3) << with_transform;
    EXPECT_NEAR(box.max().y() + m.georeference.origin.y(), 463020.0, 1e-3) << with_transform;
    EXPECT_NEAR(box.max().z(), 6.0, 1e-4);
    // 6 box faces of 100 + 60·4 m² and a 30 × 30 m ground plane.
    EXPECT_NEAR(surface_area(m.mesh), 2 * 100 + 4 * 60 + 900, 1e-2);
  }
}

TEST(CityJson, SelectsTheHighestLodOrTheOneAsked) {
  testing::ScratchDir dir;
  const std::string model = R"({"type": "CityJSON", "version": "2.0",
      "CityObjects": {"b": {"type": "Building", "geometry": [
         {"type": "Solid", "lod": "1", "boundaries": )" + box_boundaries(0) + R"(},
         {"type": "Solid", "lod": "2.2", "boundaries": )" + box_boundaries(8) + R"(}]}},
      "vertices": [)" + box_vertices(0, 0, 6) + "," + box_vertices(0, 0, 9) + "]}";
  const auto path = dir.write("lods.json", model);
  EXPECT_NEAR(bounding_box(read_cityjson(path).mesh).max().z(), 9.0, 1e-4);
  CityJsonOptions lod1;
  lod1.lod = "1";
  const CityModel m1 = read_cityjson(path, lod1);
  EXPECT_NEAR(bounding_box(m1.mesh).max().z(), 6.0, 1e-4);
  EXPECT_EQ(m1.lods_available, (std::vector<std::string>{"1", "2.2"}));
  CityJsonOptions lod3;
  lod3.lod = "3";
  try {
    read_cityjson(path, lod3);
    FAIL() << "LoD 3 does not exist";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("available: 1, 2.2"), std::string::npos) << e.what();
  }
}

TEST(CityJson, TriangulatesPolygonsWithHoles) {
  testing::ScratchDir dir;
  // A flat 10 × 10 roof with a 4 × 4 courtyard as a MultiSurface.
  const std::string model = R"({"type": "CityJSON", "version": "1.0",
      "CityObjects": {"r": {"type": "BuildingPart", "geometry": [{"type": "MultiSurface", "lod": 2,
         "boundaries": [[[0, 1, 2, 3], [4, 7, 6, 5]]]}]}},
      "vertices": [[0,0,3],[10,0,3],[10,10,3],[0,10,3],[3,3,3],[7,3,3],[7,7,3],[3,7,3]]})";
  CityJsonOptions no_ground;
  no_ground.ground_plane = false;
  const CityModel m = read_cityjson(dir.write("hole.json", model), no_ground);
  EXPECT_NEAR(surface_area(m.mesh), 100.0 - 16.0, 1e-6);
  for (std::size_t t = 0; t < m.mesh.num_triangles(); ++t) EXPECT_GT(triangle_normal(m.mesh, t).z(), 0.99f);
  EXPECT_EQ(m.georeference.epsg, 0);  // no referenceSystem: unknown
}

TEST(CityJson, ModelsWithoutBuildingsAreRejected) {
  testing::ScratchDir dir;
  const std::string terrain_only = R"({"type": "CityJSON", "version": "2.0",
      "CityObjects": {"t": {"type": "TINRelief", "geometry": [{"type": "CompositeSurface", "lod": "1",
         "boundaries": [[[0, 1, 2]]]}]}}, "vertices": [[0,0,0],[1,0,0],[0,1,0]]})";
  try {
    read_cityjson(dir.write("terrain.json", terrain_only));
    FAIL() << "a model without buildings must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no buildings"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("terrain.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_cityjson(dir.write("broken.json", "{\"type\": \"CityJSON\", ")), InputError);
  EXPECT_THROW(read_cityjson(dir.write("other.json", R"({"type": "FeatureCollection"})")), InputError);
  EXPECT_THROW(read_cityjson(dir.file("missing.json")), InputError);
  const std::string bad_index = R"({"type": "CityJSON", "version": "2.0", "CityObjects": {"b": {"type": "Building",
      "geometry": [{"type": "MultiSurface", "lod": "1", "boundaries": [[[0, 1, 7]]]}]}}, "vertices": [[0,0,0],[1,0,0]]})";
  EXPECT_THROW(read_cityjson(dir.write("index.json", bad_index)), InputError);
}

// Found by fuzz_cityjson: a selected object type whose polygons were all degenerate had no triangle
// count, and the summary's log line threw std::out_of_range (an "internal error" for a bad file).
TEST(CityJson, ATypeWithOnlyDegeneratePolygonsCountsZeroTriangles) {
  testing::ScratchDir dir;
  const std::string model = R"({"type": "CityJSON", "version": "1.1", "CityObjects": {
      "b1": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries": )" +
                            box_boundaries(0) + R"(}]},
      "w1": {"type": "WaterBody", "geometry": [{"type": "MultiSurface", "lod": "1", "boundaries": [[[0, 1, 0]]]}]}},
      "vertices": [)" + box_vertices(0, 0, 6) + "]}";
  const CityModel m = read_cityjson(dir.write("degenerate.json", model));
  EXPECT_EQ(m.objects_by_type.at("WaterBody"), 1u);
  EXPECT_EQ(m.triangles_by_type.at("WaterBody"), 0u);
  EXPECT_GT(m.triangles_by_type.at("Building"), 0u);
}

// Found by fuzz_cityjson: a CityObject that is a number made json::value() throw type_error (an
// "internal error"). Members of the wrong JSON type are skipped or named in an InputError.
TEST(CityJson, MembersOfTheWrongJsonTypeAreSkippedOrRejected) {
  testing::ScratchDir dir;
  const std::string building = R"("b1": {"type": "Building", "geometry": [7, {"type": "Solid", "lod": "1", "boundaries": )" +
                               box_boundaries(0) + "}]}";
  const std::string vertices = R"(, "vertices": [)" + box_vertices(0, 0, 6) + "]}";
  const CityModel m = read_cityjson(dir.write(
      "odd.json", R"({"type": "CityJSON", "version": "1.1", "CityObjects": {"x": 3.5, "y": {"type": 4}, )" + building +
                      "}" + vertices));
  EXPECT_EQ(m.buildings, 1u);
  EXPECT_GT(m.triangles_by_type.at("Building"), 0u);
  EXPECT_THROW(read_cityjson(dir.write("version.json", R"({"type": "CityJSON", "version": 2, "CityObjects": {)" +
                                                           building + "}" + vertices)),
               InputError);
  EXPECT_THROW(read_cityjson(dir.write("type.json", R"({"type": 1, "version": "1.1", "CityObjects": {)" + building + "}" +
                                                        vertices)),
               InputError);
}

// Found by fuzz_cityjson: a float index (2e67) was converted to an integer (undefined behaviour,
// UBSan) before the range check. Floats, negative and huge indices are each one InputError.
TEST(CityJson, NonIntegerVertexIndicesAreRejected) {
  testing::ScratchDir dir;
  for (const std::string index : {"2e67", "1.0", "-1", "18446744073709551615", "\"1\""}) {
    const std::string model = R"({"type": "CityJSON", "version": "2.0", "CityObjects": {"b": {"type": "Building",
      "geometry": [{"type": "MultiSurface", "lod": "1", "boundaries": [[[0, 1, )" + index +
                              R"(]]]}]}}, "vertices": [[0,0,0],[1,0,0],[0,1,0]]})";
    try {
      read_cityjson(dir.write("index.json", model));
      ADD_FAILURE() << "index " << index << " must be rejected";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("index.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("vertex index"), std::string::npos) << e.what();
    }
  }
}

// A unit cube [0, 1]^3 as a MultiSurface template with LoD `lod` (template vertices 0-7).
std::string cube_templates(const std::string& lod) {
  return R"("geometry-templates": {"templates": [{"type": "MultiSurface", "lod": ")" + lod + R"(", "boundaries":
      [[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]}],
    "vertices-templates": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1]]},)";
}

std::string tree(int reference_vertex, const std::string& matrix) {
  return R"({"type": "SolitaryVegetationObject", "geometry": [{"type": "GeometryInstance", "template": 0,
      "boundaries": [)" + std::to_string(reference_vertex) + R"(], "transformationMatrix": [)" + matrix + "]}]}";
}

// Trees and street furniture in real CityJSON are often templates placed by GeometryInstance; they
// are obstacles like any other object (they were skipped, so a plan could fly through them).
TEST(CityJson, PlacesGeometryInstancesAtTheirReferencePointByTheirMatrix) {
  testing::ScratchDir dir;
  // Rotation by 90° about z, scale 2 horizontally and 3 vertically, lifted 0.5 m: template (x, y, z)
  // → (−2y, 2x, 3z + 0.5) + reference. Reference points: vertices 8 (30, 40, 1) and 9 (50, 0, 0).
  const std::string matrix = "0,-2,0,0, 2,0,0,0, 0,0,3,0.5, 0,0,0,1";
  const std::string model = R"({"type": "CityJSON", "version": "2.0", )" + cube_templates("2") + R"(
      "CityObjects": {"b1": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries": )" +
                            box_boundaries(0) + R"(}]}, "t1": )" + tree(8, matrix) + R"(, "t2": )" + tree(9, matrix) + R"(},
      "vertices": [)" + box_vertices(0, 0, 6) + R"(, [30, 40, 1], [50, 0, 0]]})";
  CityJsonOptions no_plane;
  no_plane.ground_plane = false;
  const CityModel m = read_cityjson(dir.write("trees.json", model), no_plane);
  EXPECT_EQ(m.objects_by_type.at("SolitaryVegetationObject"), 2u);
  EXPECT_EQ(m.triangles_by_type.at("SolitaryVegetationObject"), 24u);
  EXPECT_EQ(m.skipped_geometries, 0u);
  ASSERT_EQ(m.mesh.num_triangles(), 36u);
  EXPECT_EQ(std::count(m.target_triangles.begin(), m.target_triangles.end(), 1), 12);  // trees are obstacles only
  // Each tree's corners, in CRS coordinates: x in [ref − 2, ref], y in [ref, ref + 2], z in [ref + 0.5, ref + 3.5].
  for (const auto& [reference, name] : {std::pair{Vec3d(30, 40, 1), "t1"}, std::pair{Vec3d(50, 0, 0), "t2"}}) {
    Eigen::AlignedBox3d placed;
    for (const Vec3f& v : m.mesh.vertices) {
      const Vec3d p = v.cast<double>() + m.georeference.origin;
      if ((p.head<2>() - reference.head<2>()).norm() < 5) placed.extend(p);
    }
    EXPECT_NEAR((placed.min() - (reference + Vec3d(-2, 0, 0.5))).norm(), 0.0, 1e-4) << name;
    EXPECT_NEAR((placed.max() - (reference + Vec3d(0, 2, 3.5))).norm(), 0.0, 1e-4) << name;
  }
}

TEST(CityJson, AnInstancedTreeIsInTheProxysHeightMap) {
  testing::ScratchDir dir;
  // A 6-m building and, 30 m away, a tree: the unit cube scaled to 4 × 4 × 12 m at CRS (155030, 463040, 0).
  const std::string model = R"({"type": "CityJSON", "version": "2.0", )" + cube_templates("1") + R"(
      "CityObjects": {"b1": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries": )" +
                            box_boundaries(0) + R"(}]}, "t1": )" + tree(8, "4,0,0,0, 0,4,0,0, 0,0,12,0, 0,0,0,1") + R"(},
      "vertices": [)" + box_vertices(155000, 463000, 6) + R"(, [155030, 463040, 0]]})";
  ProxyOptions o;
  o.source = ProxySource::CityJson;
  o.path = dir.write("tree.json", model);
  o.cell_size_m = 0.5;
  const Proxy p = build_proxy(o);
  const HeightMap& hm = p.height_map;
  auto height_at = [&](double crs_x, double crs_y) {
    return hm.at(hm.column_of(crs_x - p.georeference.origin.x()), hm.row_of(crs_y - p.georeference.origin.y()));
  };
  EXPECT_NEAR(height_at(155032, 463042) + p.georeference.origin.z(), 12.0, 0.05);  // the tree's crown
  EXPECT_NEAR(height_at(155005, 463005) + p.georeference.origin.z(), 6.0, 0.05);   // the building's roof
  EXPECT_NEAR(hm.height_range().second + p.georeference.origin.z(), 12.0, 0.05);
  EXPECT_EQ(p.statistics["cityjson"]["objects_by_type"]["SolitaryVegetationObject"], 1);
  EXPECT_EQ(p.statistics["cityjson"]["skipped_geometries"], 0);
}

TEST(CityJson, AnInstancesLodIsItsTemplates) {
  testing::ScratchDir dir;
  // A building given as an instance of an LoD 2 template, asked for at LoD 2.
  const std::string model = R"({"type": "CityJSON", "version": "2.0", )" + cube_templates("2") + R"(
      "CityObjects": {"b": {"type": "Building", "geometry": [{"type": "GeometryInstance", "template": 0,
        "boundaries": [0], "transformationMatrix": [10,0,0,0, 0,10,0,0, 0,0,10,0, 0,0,0,1]}]}},
      "vertices": [[0, 0, 0]]})";
  CityJsonOptions lod2;
  lod2.lod = "2";
  const CityModel m = read_cityjson(dir.write("instance.json", model), lod2);
  EXPECT_EQ(m.buildings, 1u);
  EXPECT_EQ(m.lods_available, (std::vector<std::string>{"2"}));
  EXPECT_EQ(m.triangles_by_type.at("Building"), 12u);
}

TEST(CityJson, MalformedGeometryInstancesAreRejected) {
  testing::ScratchDir dir;
  const std::string identity = "1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1";
  auto model = [&](const std::string& templates, const std::string& instance) {
    return R"({"type": "CityJSON", "version": "2.0", )" + templates + R"( "CityObjects": {"b1": {"type": "Building",
        "geometry": [{"type": "Solid", "lod": "1", "boundaries": )" + box_boundaries(0) + R"(}]}, "t": )" + instance +
           R"(}, "vertices": [)" + box_vertices(0, 0, 6) + "]}";
  };
  const std::string cube = cube_templates("2");
  const std::string no_instance_vertex = R"({"type": "SolitaryVegetationObject", "geometry": [{"type":
      "GeometryInstance", "template": 0, "boundaries": [], "transformationMatrix": [)" + identity + "]}]}";
  const std::string wrong_template = R"({"type": "SolitaryVegetationObject", "geometry": [{"type":
      "GeometryInstance", "template": 1, "boundaries": [0], "transformationMatrix": [)" + identity + "]}]}";
  const std::string bad_template_index = R"("geometry-templates": {"templates": [{"type": "MultiSurface",
      "boundaries": [[[0, 1, 9]]]}], "vertices-templates": [[0,0,0],[1,0,0],[0,1,0]]},)";
  const std::pair<std::string, std::string> cases[] = {
      {model(cube, tree(8, identity)), "reference point"},               // vertex 8 does not exist
      {model(cube, no_instance_vertex), "reference point"},
      {model(cube, wrong_template), "needs 'template'"},                  // one template only
      {model("", tree(0, identity)), "needs 'template'"},                 // no templates at all
      {model(cube, tree(0, "1,0,0,0, 0,1,0,0, 0,0,1,0")), "16 numbers"},
      {model(cube, tree(0, "1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1")), "affine"},
      {model(bad_template_index, tree(0, identity)), "template vertex index 9 out of range"},
      {model(R"("geometry-templates": {"templates": []},)", tree(0, identity)), "'vertices-templates'"},
      {model(R"("geometry-templates": {"templates": [], "vertices-templates": [[0, 0]]},)", tree(0, identity)),
       "template vertex 0"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      read_cityjson(dir.write("instance.json", text));
      ADD_FAILURE() << "must be rejected (" << expected << "): " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("instance.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

// The same model as one CityJSON document and as a CityJSONSeq (header line, one feature per line,
// each with its own vertices numbered from 0): the readers must agree.
TEST(CityJson, ReadsCityJsonSeqAsTheEquivalentDocument) {
  testing::ScratchDir dir;
  const std::string transform = R"("transform": {"scale": [0.01, 0.01, 0.01], "translate": [155000, 463000, 0]},
      "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/7415"})";
  const std::string matrix = "2,0,0,0, 0,2,0,0, 0,0,5,0, 0,0,0,1";
  const std::string b1 = R"({"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries": )" +
                         box_boundaries(0) + "}]}";
  // Integer vertices: box 1 at the origin, box 2 at (20 m, 0), the tree's reference point at (40 m, 5 m).
  const std::string v1 = "[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],[0,0,600],[1000,0,600],[1000,1000,600],[0,1000,600]";
  const std::string v2 = "[2000,0,0],[3000,0,0],[3000,1000,0],[2000,1000,0],[2000,0,900],[3000,0,900],[3000,1000,900],"
                         "[2000,1000,900],[4000,500,0]";
  auto b2 = [&](int base) {
    return R"({"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries": )" + box_boundaries(base) +
           "}]}";
  };
  const std::string templates = cube_templates("2");
  const std::string document = R"({"type": "CityJSON", "version": "2.0", )" + transform + ", " + templates +
                               R"("CityObjects": {"b1": )" + b1 + R"(, "b2": )" + b2(8) + R"(, "t": )" + tree(16, matrix) +
                               R"(}, "vertices": [)" + v1 + "," + v2 + "]}";
  auto one_line = [](std::string json) {  // each document of a sequence is one line
    std::replace(json.begin(), json.end(), '\n', ' ');
    return json + "\n";
  };
  const std::string sequence =
      one_line(R"({"type": "CityJSON", "version": "2.0", )" + transform + ", " + templates +
               R"( "CityObjects": {}, "vertices": []})") +
      one_line(R"({"type": "CityJSONFeature", "id": "b1", "CityObjects": {"b1": )" + b1 + R"(}, "vertices": [)" + v1 +
               "]}") +
      "\n" +
      one_line(R"({"type": "CityJSONFeature", "id": "b2", "CityObjects": {"b2": )" + b2(0) + R"(, "t": )" +
               tree(8, matrix) + R"(}, "vertices": [)" + v2 + "]}");
  // The document on one line, as a minified file: a whole document on the first line is not a sequence.
  const std::string minified = one_line(document);
  const CityModel whole = read_cityjson(dir.write("whole.city.json", document));
  for (const auto& [name, text] : {std::pair{"seq.city.jsonl", sequence}, std::pair{"min.city.json", minified}}) {
    const CityModel m = read_cityjson(dir.write(name, text));
    EXPECT_EQ(m.buildings, 2u) << name;
    EXPECT_EQ(m.objects_by_type, whole.objects_by_type) << name;
    EXPECT_EQ(m.triangles_by_type, whole.triangles_by_type) << name;
    EXPECT_EQ(m.georeference.epsg, 7415) << name;
    EXPECT_EQ(m.georeference.origin, whole.georeference.origin) << name;
    const Box3f a = bounding_box(m.mesh), b = bounding_box(whole.mesh);
    EXPECT_LT((a.min() - b.min()).norm() + (a.max() - b.max()).norm(), 1e-4f) << name;
    EXPECT_NEAR(surface_area(m.mesh), surface_area(whole.mesh), 1e-3) << name;
  }
  // The tree: the cube scaled 2 × 2 × 5 at (155040, 463005, 0); the second box 9 m high.
  EXPECT_EQ(whole.triangles_by_type.at("SolitaryVegetationObject"), 12u);
  EXPECT_NEAR(bounding_box(whole.mesh).max().z(), 9.0, 1e-4);
  EXPECT_NEAR(bounding_box(whole.mesh).max().x() + whole.georeference.origin.x(), 155042.0 + 10.0, 1e-3);  // + plane

  const std::string header = R"({"type": "CityJSON", "version": "2.0", "CityObjects": {}, "vertices": []})";
  std::string feature = R"({"type": "CityJSONFeature", "id": "b1", "CityObjects": {"b1": )" + b1 +
                        R"(}, "vertices": [)" + box_vertices(0, 0, 6) + "]}";
  std::replace(feature.begin(), feature.end(), '\n', ' ');
  std::string beyond = std::regex_replace(feature, std::regex("\"b1\""), "\"b2\"");
  beyond.replace(beyond.find("[[[[0"), 5, "[[[[9");  // the first vertex of b2's first ring: 9 of 8
  const std::pair<std::string, std::string> bad[] = {
      {header + "\n" + feature + "\n{not json\n", "line 3: invalid JSON"},
      {header + "\n" + feature + "\n" + feature + "\n", "line 3: city object 'b1' is in two features"},
      {header + "\n" + R"({"type": "CityJSONFeature", "CityObjects": {}})" + "\n", "line 2: not a CityJSONFeature"},
      {R"({"type": "Feature"})" "\n" + feature + "\n", "not a CityJSON file"},
      // Indices of the second feature beyond its own vertices (into the first's): an error, not a wrong mesh.
      {header + "\n" + feature + "\n" + beyond, "line 3: object b2: vertex index 9 out of range (the feature has 8 vertices"},
  };
  for (const auto& [text, expected] : bad) {
    try {
      read_cityjson(dir.write("bad.city.jsonl", text));
      ADD_FAILURE() << "must be rejected: " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.city.jsonl: " + expected), std::string::npos) << e.what();
    }
  }
}

std::filesystem::path sample_file(const std::string& name) {
  return std::filesystem::path(RECONPLAN_SOURCE_DIR) / "tests" / "data" / "cityjson" / name;
}

TEST(CityJson, ReadsTheRotterdamSample) {
  const auto path = sample_file("rotterdam_subset.json");
  ASSERT_TRUE(std::filesystem::exists(path)) << "the test data is part of the repository: " << path;
  const CityModel m = read_cityjson(path);
  EXPECT_EQ(m.version, "2.0");
  EXPECT_EQ(m.buildings, 16u);
  EXPECT_EQ(m.skipped_surfaces, 12u);  // the file has 12 zero-area walls, rings like [66, 66, 84, 84]
  EXPECT_EQ(m.surfaces, 248u - 12u);  // every other polygon is triangulated
  // RD New coordinates: the origin is near the data, the local mesh near zero.
  EXPECT_NEAR(m.georeference.origin.x(), 90409.32 + 500, 600);
  EXPECT_NEAR(m.georeference.origin.y(), 435440.44 + 200, 600);
  EXPECT_LT(bounding_box(m.mesh).max().head<2>().cwiseAbs().maxCoeff(), 500.f);
}

TEST(CityJson, BuildsAProxyFromTheDenHaagSample) {
  const auto path = sample_file("denhaag_subset.city.json");
  ASSERT_TRUE(std::filesystem::exists(path)) << "the test data is part of the repository: " << path;
  ProxyOptions o;
  o.source = ProxySource::CityJson;
  o.path = path;
  o.cell_size_m = 0.5;
  const Proxy p = build_proxy(o);
  EXPECT_EQ(p.statistics["cityjson"]["version"], "1.1");
  EXPECT_GT(p.statistics["cityjson"]["buildings"].get<int>(), 0);
  EXPECT_FALSE(p.georeference.known());  // the file names no reference system
  // The metadata's extent tops out at 14.739 m.
  EXPECT_NEAR(p.height_map.height_range().second, 14.739, 0.01);
  EXPECT_NEAR(p.height_map.height_range().first, 3.451, 0.01);
}

}  // namespace
}  // namespace reconplan::proxy
