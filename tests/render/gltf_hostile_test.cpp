// SPDX-License-Identifier: Apache-2.0
// Hostile glTF files: Debian's assimp-testmodels glTF2 folder (broken files assimp tests itself
// against: indices out of range, wrong JSON types, recursive nodes, infinities, a missing buffer,
// no scene, Draco) and files this test writes (a non-finite matrix, an exponential node graph,
// a truncated GLB, random byte flips).  Each broken file must fail with ONE line that starts with
// the file's path and names the problem; each valid one must load.  Never a crash or a hang.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "gltf_loader.h"
#include "gltf_test_scene.h"

namespace {

namespace fs = std::filesystem;

// What a load must give: ok (empty `expect`), or a failure whose line contains `expect`.
struct Case {
  const char* file;
  const char* expect;
};

// The whole glTF2 folder of assimp-testmodels 5.2.5 (every .gltf/.glb in it).
const Case kAssimp[] = {
    {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", ""},
    {"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", ""},  // odd normals: renormalised, geometry fine
    {"BoxTexcoords-glTF/boxTexcoords.gltf", ""},
    {"BoxTextured-glTF/BoxTextured.gltf", ""},
    {"BoxTextured-glTF-Binary/BoxTextured.glb", ""},
    {"BoxTextured-glTF-Embedded/BoxTextured.gltf", ""},
    {"BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", ""},
    {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", "requires extension KHR_technique_webgl"},
    {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "POSITION) element 0 is not finite (-inf"},
    {"ClearCoat-glTF/ClearCoatTest.gltf", ""},
    {"IncorrectVertexArrays/Cube.gltf", "35 indices is not a whole number of triangles"},
    {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "index 0 is 65535, out of range for 24 vertices"},
    {"IndexOutOfRange/IndexOutOfRange.gltf", "is 255, out of range for 24 vertices"},
    {"MissingBin/BoxTextured.gltf", "BoxTextured0.bin"},
    {"RecursiveNodes/RecursiveNodes.gltf", "node 0 is its own ancestor"},
    {"SchemaFailures/sceneWrongType.gltf", "scene must be a non-negative integer (it is a string)"},
    {"TestNoRootNode/NoScene.gltf", "the file has no scene"},
    {"TestNoRootNode/SceneWithoutNodes.gltf", "scene 0 has no triangles"},
    {"cameras/Cameras.gltf", ""},
    {"draco/2CylinderEngine.gltf", "requires extension KHR_draco_mesh_compression"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", "mode POINTS (0) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf", "mode LINES (1) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", "mode LINE_LOOP (2) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_03.gltf", "mode LINE_STRIP (3) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", "mode TRIANGLE_STRIP (5) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", "mode TRIANGLE_FAN (6) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf", "mode POINTS (0) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf", "mode LINES (1) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", "mode LINE_LOOP (2) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", "mode LINE_STRIP (3) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf", "mode TRIANGLE_STRIP (5) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", "mode TRIANGLE_FAN (6) skipped"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_14.gltf", ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_15.gltf", ""},
    {"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", ""},
    {"issue_3269/texcoord_crash.gltf", ""},
    {"simple_skin/simple_skin.gltf", ""},
    {"textureTransform/TextureTransformTest.gltf", ""},
    {"wrongTypes/badArray.gltf", "meshes[0].primitives must be an array (it is an object)"},
    {"wrongTypes/badExtension.gltf", "extensions.KHR_texture_transform must be an object (it is a string)"},
    {"wrongTypes/badNumber.gltf", "materials[0].normalTexture.index is missing"},
    {"wrongTypes/badObject.gltf", "materials[0].pbrMetallicRoughness must be an object (it is an array)"},
    {"wrongTypes/badString.gltf", "scenes[0].name must be a string (it is 42)"},
    {"wrongTypes/badUint.gltf", "baseColorTexture.index must be a non-negative integer (it is -1)"},
};

// A failure is one line starting with the path; a success has triangles with finite data.
// expect "*": any one-line failure.
void expect_outcome(const std::string& path, const std::string& expect) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto g = media::render::gltf::load_gltf(path);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 5.0) << path << " took " << s << " s";
  if (expect.empty()) {
    ASSERT_TRUE(g) << g.error().message;
    EXPECT_GT(g.value().mesh.triangle_count(), 0u) << path;
    for (const auto& v : g.value().mesh.vertices) {
      ASSERT_TRUE(std::isfinite(v.position.x + v.position.y + v.position.z + v.normal.x + v.normal.y + v.normal.z))
          << path;
    }
    return;
  }
  ASSERT_FALSE(g) << path << " loaded; expected: " << expect;
  const std::string& m = g.error().message;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << m;
  if (expect != "*") {
    EXPECT_NE(m.find(expect), std::string::npos) << m << "\n  expected to contain: " << expect;
  }
}

TEST(GltfHostile, AssimpTestModels) {
  const fs::path root = POLYVOL_ASSIMP_GLTF2_DIR;
  if (!fs::is_directory(root)) FAIL() << root << " missing: install assimp-testmodels (scripts/install-deps.sh)";
  std::set<std::string> listed;
  for (const Case& c : kAssimp) {
    listed.insert(c.file);
    SCOPED_TRACE(c.file);
    expect_outcome((root / c.file).string(), c.expect);
  }
  // Every glTF file of the folder is in the table (a new package version adds cases, not gaps).
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    EXPECT_TRUE(listed.count(fs::relative(e.path(), root).string())) << e.path() << " is not in the table";
  }
}

struct GltfHostileWritten : ::testing::Test {
  fs::path dir = polyvol_test::fresh_dir("gltf_hostile");
  void TearDown() override { fs::remove_all(dir); }

  // One triangle on node 0, with `edit` applied to the JSON.
  std::string write(const std::string& stem, const std::function<void(nlohmann::json&)>& edit, bool glb = false) {
    polyvol_test::BinBuilder bin;
    nlohmann::json j;
    const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const int pos = polyvol_test::add_accessor(j, bin, tri, sizeof tri, 5126, "VEC3", 3);
    j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    edit(j);
    return glb ? polyvol_test::write_glb(dir, stem, j, bin) : polyvol_test::write_gltf(dir, stem, j, bin);
  }
};

TEST_F(GltfHostileWritten, BrokenReferencesAndValues) {
  expect_outcome(write("ok", [](nlohmann::json&) {}), "");
  // 1e300 · 1e300 overflows double: the composed transform is refused, not rendered as inf.
  expect_outcome(write("overflow", [](nlohmann::json& j) {
                   j["nodes"][0]["scale"] = {1e300, 1, 1};
                   j["nodes"].push_back({{"scale", {1e300, 1, 1}}, {"children", {0}}});
                   j["scenes"][0]["nodes"] = {1};
                 }),
                 "node 0: its world transform overflows");
  expect_outcome(write("zeroquat", [](nlohmann::json& j) { j["nodes"][0]["rotation"] = {0, 0, 0, 0}; }),
                 "node 0: rotation quaternion has zero length");
  expect_outcome(write("far", [](nlohmann::json& j) { j["nodes"][0]["translation"] = {0, 0, 2e7}; }),
                 "beyond 1e+07 m");
  expect_outcome(write("bright", [](nlohmann::json& j) {
                   j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 1e300}}};
                   j["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
                 }),
                 "intensity 1e+300 is not in [0, 1e+10]");
  expect_outcome(write("badmesh", [](nlohmann::json& j) { j["nodes"][0]["mesh"] = 3; }), "mesh 3 does not exist");
  expect_outcome(write("badnode", [](nlohmann::json& j) { j["scenes"][0]["nodes"] = {5}; }), "node 5 does not exist");
  expect_outcome(write("badaccessor", [](nlohmann::json& j) { j["accessors"][0]["count"] = 4; }),
                 "4 elements run past bufferView 0");
  expect_outcome(write("badview", [](nlohmann::json& j) { j["bufferViews"][0]["byteLength"] = 4000; }),
                 "runs past its buffer");
  expect_outcome(write("badlight", [](nlohmann::json& j) {
                   j["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 2;
                 }),
                 "light 2 does not exist (0 lights)");
  expect_outcome(write("badcone", [](nlohmann::json& j) {
                   j["extensions"]["KHR_lights_punctual"]["lights"] = {
                       {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.6}, {"outerConeAngle", 0.5}}}}};
                   j["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
                 }),
                 "need 0 <= inner < outer");
  expect_outcome(write("sparse", [](nlohmann::json& j) {
                   j["accessors"][0]["sparse"] = {{"count", 1},
                                                  {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                                  {"values", {{"bufferView", 0}}}};
                 }),
                 "sparse accessors are not supported");
  // 2^24 instances of one triangle through a chain of nodes with two children each: refused at
  // the instance bound instead of allocating gigabytes.
  expect_outcome(write("explode", [](nlohmann::json& j) {
                   j["nodes"] = nlohmann::json::array();
                   for (int i = 0; i < 24; ++i) j["nodes"].push_back({{"children", {i + 1, i + 1}}});
                   j["nodes"].push_back({{"mesh", 0}});
                 }),
                 "node instances");
}

// The triangle bound counts instances before anything is allocated: 4 instances of one triangle
// against a bound of 3 (the default, 4 M, works the same; a test of it would allocate ~430 MB).
TEST_F(GltfHostileWritten, TriangleBoundAfterInstancing) {
  const std::string path = write("instances", [](nlohmann::json& j) {
    j["nodes"] = {{{"children", {1, 1, 1, 1}}}, {{"mesh", 0}}};
  });
  media::render::gltf::LoadOptions lo;
  lo.max_triangles = 4;
  EXPECT_TRUE(media::render::gltf::load_gltf(path, lo));
  lo.max_triangles = 3;
  const auto g = media::render::gltf::load_gltf(path, lo);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("more than 3 triangles after instancing"), std::string::npos) << g.error().message;
}

TEST_F(GltfHostileWritten, TruncatedAndGarbageFiles) {
  const std::string glb = write("whole", [](nlohmann::json&) {}, true);
  expect_outcome(glb, "");
  std::ifstream in(glb, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  for (std::size_t cut : {std::size_t(0), std::size_t(11), std::size_t(20), bytes.size() / 2, bytes.size() - 4}) {
    const fs::path p = dir / ("cut" + std::to_string(cut) + ".glb");
    polyvol_test::write_bytes(p, bytes.data(), cut);
    expect_outcome(p.string(), "*");
  }
  expect_outcome((dir / "absent.gltf").string(), "not a readable file");
  polyvol_test::write_bytes(dir / "text.gltf", "not json", 8);
  expect_outcome((dir / "text.gltf").string(), "*");
  polyvol_test::write_bytes(dir / "array.gltf", "[1, 2]", 6);
  expect_outcome((dir / "array.gltf").string(), "the top level must be an object");
}

// 400 single-byte corruptions of a valid .gltf and .glb (a fixed seed): each loads or fails with
// one line — never a crash, a hang or a non-finite vertex.
TEST_F(GltfHostileWritten, RandomByteFlips) {
  std::mt19937 rng(12345);
  for (bool glb : {false, true}) {
    const std::string path = write("flip", [](nlohmann::json&) {}, glb);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    in.close();
    for (int k = 0; k < 200; ++k) {
      std::string b = bytes;
      const std::size_t at = rng() % b.size();
      b[at] = char(rng() & 0xFF);
      polyvol_test::write_bytes(path, b.data(), b.size());
      const auto t0 = std::chrono::steady_clock::now();
      const auto g = media::render::gltf::load_gltf(path);
      EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
      if (!g) {
        EXPECT_EQ(g.error().message.find('\n'), std::string::npos) << g.error().message;
        continue;
      }
      for (const auto& v : g.value().mesh.vertices) {
        ASSERT_TRUE(std::isfinite(v.position.x + v.position.y + v.position.z + v.normal.x + v.normal.y + v.normal.z));
      }
    }
  }
}

}  // namespace
