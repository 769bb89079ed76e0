// SPDX-License-Identifier: Apache-2.0
// The glTF 2.0 loader (src/render/gltf_loader.h) on a scene this test writes: a node hierarchy
// with TRS and matrix transforms and a mirroring node, indexed and non-indexed triangles, a
// POINTS primitive (skipped), a material, a perspective camera, the three KHR_lights_punctual
// types and a medium named in the scene's extras — as .gltf + .bin and as .glb.  Every expected
// value is worked out by hand from the transforms below (no loader code involved).
#include <gtest/gtest.h>

#include <cmath>

#include "gltf_loader.h"
#include "gltf_scene.h"
#include "gltf_test_scene.h"

namespace {

using media::render::gltf::GltfScene;
using media::render::gltf::KhrLightType;
using polyvol_test::BinBuilder;

constexpr double kPi = 3.14159265358979323846;
constexpr int kFloat = 5126, kU16 = 5123;

// Float data: |error| of one float rounding of values up to ~10 is below 1e-6 (2^-24 · 16).
constexpr double kTol = 1e-6;

nlohmann::json test_scene_json(BinBuilder& bin) {
  nlohmann::json j;
  const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float nrm[9] = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::uint16_t idx[3] = {0, 1, 2};
  const int pos = polyvol_test::add_accessor(j, bin, tri, sizeof tri, kFloat, "VEC3", 3);
  const int nor = polyvol_test::add_accessor(j, bin, nrm, sizeof nrm, kFloat, "VEC3", 3);
  const int ind = polyvol_test::add_accessor(j, bin, idx, sizeof idx, kU16, "SCALAR", 3);
  j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 0.125, 1.0}}}}}};
  j["meshes"] = {
      {{"primitives", {{{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}}, {"indices", ind}, {"material", 0}}}}},
      {{"primitives", {{{"attributes", {{"POSITION", pos}}}},                    // non-indexed, no normals
                       {{"attributes", {{"POSITION", pos}}}, {"mode", 0}}}}}};  // POINTS: skipped
  const double s = std::sqrt(0.5);
  j["cameras"] = {{{"type", "perspective"}, {"name", "cam"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 50.0}}}}};
  j["extensionsUsed"] = {"KHR_lights_punctual"};
  j["extensions"]["KHR_lights_punctual"]["lights"] = {
      {{"type", "directional"}, {"name", "sun"}, {"intensity", 683.0 * 3.0}},
      {{"type", "point"}, {"name", "bulb"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 683.0 * 2.0}, {"range", 10.0}},
      {{"type", "spot"}, {"name", "lamp"}, {"intensity", 683.0}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}}};
  j["nodes"] = {
      // 0: root, T·R·S = translate (1, 2, 3) · rotate 90° about +y · scale 2
      {{"translation", {1, 2, 3}}, {"rotation", {0, s, 0, s}}, {"scale", {2, 2, 2}}, {"children", {1}}},
      // 1: matrix = translate (0, 1, 0) (column-major), the indexed triangle
      {{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 0, 1}}, {"mesh", 0}},
      // 2: mirror x, the non-indexed triangle (and the POINTS primitive)
      {{"scale", {-1, 1, 1}}, {"translation", {0, 0, -5}}, {"mesh", 1}},
      // 3: camera at (0, 1, 5) looking down −z
      {{"translation", {0, 1, 5}}, {"camera", 0}},
      // 4: the sun, rotated −90° about x: (0, 0, −1) → (0, −1, 0)
      {{"rotation", {-s, 0, 0, s}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
      // 5: the bulb at (2, 3, 4)
      {{"translation", {2, 3, 4}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
      // 6: the lamp at (0, 4, 0) looking down
      {{"translation", {0, 4, 0}}, {"rotation", {-s, 0, 0, s}}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}}};
  j["scenes"] = {{{"nodes", {0, 2, 3, 4, 5, 6}}, {"extras", {{"polyvol_medium", "fog.json"}}}}};
  j["scene"] = 0;
  return j;
}

void expect_near3(glm::dvec3 a, glm::dvec3 b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

void check_scene(const GltfScene& g, const std::filesystem::path& dir) {
  // Two rendered triangles (indexed + non-indexed), three vertices each.
  ASSERT_EQ(g.mesh.triangle_count(), 2u);
  ASSERT_EQ(g.mesh.vertices.size(), 6u);
  // Triangle 1: p → T·R·S·(p + (0, 1, 0)); R_y(90°): (x, y, z) → (z, y, −x).
  //   (0,0,0) → 2·(0,1,0) = (0,2,0) → (0,2,0) → (1,4,3)
  //   (1,0,0) → (2,2,0) → (0,2,−2) → (1,4,1)
  //   (0,1,0) → (0,4,0) → (0,4,0) → (1,6,3)
  expect_near3(g.mesh.vertices[0].position, {1, 4, 3}, kTol, "v0");
  expect_near3(g.mesh.vertices[1].position, {1, 4, 1}, kTol, "v1");
  expect_near3(g.mesh.vertices[2].position, {1, 6, 3}, kTol, "v2");
  // Normal (0, 0, 1) under R_y(90°) (uniform scale): (1, 0, 0); the winding agrees with it.
  expect_near3(g.mesh.vertices[0].normal, {1, 0, 0}, kTol, "n0");
  expect_near3(g.mesh.vertices[0].albedo, {0.5, 0.25, 0.125}, kTol, "albedo");
  // Triangle 2: mirrored x, moved to z = −5: (0,0,−5), (−1,0,−5), (0,1,−5), winding reversed so
  // the face still points to +z (the mirror of a +z face is a +z face): order v0, v2, v1.
  expect_near3(g.mesh.vertices[3].position, {0, 0, -5}, kTol, "w0");
  expect_near3(g.mesh.vertices[4].position, {0, 1, -5}, kTol, "w1");
  expect_near3(g.mesh.vertices[5].position, {-1, 0, -5}, kTol, "w2");
  expect_near3(g.mesh.vertices[3].normal, {0, 0, 1}, kTol, "flat normal");
  expect_near3(g.mesh.vertices[3].albedo, {1, 1, 1}, kTol, "default material");
  ASSERT_EQ(g.notes.size(), 1u);
  EXPECT_NE(g.notes[0].find("POINTS"), std::string::npos) << g.notes[0];
  // Camera.
  ASSERT_EQ(g.cameras.size(), 1u);
  EXPECT_EQ(g.cameras[0].name, "cam");
  expect_near3(g.cameras[0].eye, {0, 1, 5}, kTol, "eye");
  expect_near3(g.cameras[0].forward, {0, 0, -1}, kTol, "forward");
  EXPECT_DOUBLE_EQ(g.cameras[0].yfov, 0.8);
  EXPECT_DOUBLE_EQ(g.cameras[0].zfar, 50.0);
  // Lights, in node order.
  ASSERT_EQ(g.lights.size(), 3u);
  EXPECT_EQ(g.lights[0].type, KhrLightType::directional);
  expect_near3(g.lights[0].direction, {0, -1, 0}, 1e-12, "sun direction");
  EXPECT_EQ(g.lights[1].type, KhrLightType::point);
  expect_near3(g.lights[1].position, {2, 3, 4}, 1e-12, "bulb position");
  EXPECT_DOUBLE_EQ(g.lights[1].range, 10.0);
  EXPECT_FALSE(std::isfinite(g.lights[0].range));
  EXPECT_EQ(g.lights[2].type, KhrLightType::spot);
  EXPECT_DOUBLE_EQ(g.lights[2].inner_cone, 0.2);
  EXPECT_DOUBLE_EQ(g.lights[2].outer_cone, 0.5);
  expect_near3(g.lights[2].direction, {0, -1, 0}, 1e-12, "lamp axis");
  EXPECT_EQ(std::filesystem::path(g.medium_path), dir / "fog.json");
}

struct GltfLoader : ::testing::Test {
  std::filesystem::path dir = polyvol_test::fresh_dir("gltf_loader");
  void SetUp() override { polyvol_test::write_bytes(dir / "fog.json", "{}", 2); }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

TEST_F(GltfLoader, GltfWithBinHierarchyCamerasLights) {
  BinBuilder bin;
  const std::string path = polyvol_test::write_gltf(dir, "scene", test_scene_json(bin), bin);
  auto g = media::render::gltf::load_gltf(path);
  ASSERT_TRUE(g) << g.error().message;
  check_scene(g.value(), dir);
}

TEST_F(GltfLoader, GlbSameScene) {
  BinBuilder bin;
  const std::string path = polyvol_test::write_glb(dir, "scene", test_scene_json(bin), bin);
  auto g = media::render::gltf::load_gltf(path);
  ASSERT_TRUE(g) << g.error().message;
  check_scene(g.value(), dir);
}

// The photometric → radiometric conversion and the light mapping of light_from_khr.
TEST_F(GltfLoader, KhrLightsToRendererLights) {
  BinBuilder bin;
  auto g = media::render::gltf::load_gltf(polyvol_test::write_gltf(dir, "scene", test_scene_json(bin), bin));
  ASSERT_TRUE(g) << g.error().message;
  using media::render::LightKind;
  const auto sun = media::render::gltf::light_from_khr(g.value().lights[0]);
  EXPECT_EQ(sun.kind, LightKind::directional);
  EXPECT_NEAR(sun.intensity.x, 3.0, 1e-12);  // 2049 lux / 683 lm/W = 3 W/m²
  const auto bulb = media::render::gltf::light_from_khr(g.value().lights[1]);
  EXPECT_EQ(bulb.kind, LightKind::omni);
  expect_near3(bulb.intensity, {2.0, 1.0, 0.5}, 1e-12, "bulb W/sr");
  EXPECT_DOUBLE_EQ(bulb.range, 10.0);
  // range: the specification's window (media/khr_lights.h), not a hard cut-off of 1/r².
  EXPECT_EQ(bulb.attenuation.kind, media::AttenuationKind::windowed_inverse_square);
  EXPECT_DOUBLE_EQ(bulb.attenuation.A, 10.0);
  const auto lamp = media::render::gltf::light_from_khr(g.value().lights[2]);
  EXPECT_EQ(lamp.kind, LightKind::spot);
  EXPECT_NEAR(lamp.cos_outer, std::cos(0.5), 1e-15);
  EXPECT_FALSE(std::isfinite(lamp.range));
  // The smooth falloff between the inner (0.2 rad) and outer cones; no range: plain 1/r².
  EXPECT_EQ(lamp.falloff, media::SpotFalloff::smooth);
  EXPECT_NEAR(lamp.cos_inner, std::cos(0.2), 1e-15);
  EXPECT_EQ(lamp.attenuation.kind, media::AttenuationKind::inverse_square);
}

// --light by kind, index and name; --camera by name and by eye,target,fov; the medium from extras.
TEST_F(GltfLoader, SceneChoiceByIndexNameAndKind) {
  BinBuilder bin;
  const std::string path = polyvol_test::write_glb(dir, "scene", test_scene_json(bin), bin);
  namespace g = media::render::gltf;
  g::SceneOptions o;
  g::SceneChoice c = g::choose_scene(path, "spot", "fog", o);  // --light not given: the first light
  EXPECT_EQ(c.light, "directional");
  EXPECT_EQ(std::filesystem::path(c.medium), dir / "fog.json");
  o.light_given = true;
  EXPECT_EQ(g::choose_scene(path, "spot", "fog", o).light, "spot");
  EXPECT_EQ(g::choose_scene(path, "1", "fog", o).light, "omni");
  c = g::choose_scene(path, "bulb", "fog", o);
  EXPECT_EQ(c.light, "omni");
  // The omni light's depth range reaches the farthest bounds corner from (2, 3, 4).
  EXPECT_GT(c.scene.omni.far_plane, glm::length(glm::dvec3(2, 3, 4) - glm::dvec3(-1, 0, -5)));
  EXPECT_THROW(g::choose_scene(path, "nope", "fog", o), g::SceneError);
  EXPECT_THROW(g::choose_scene(path, "7", "fog", o), g::SceneError);
  o.medium_given = true;
  EXPECT_EQ(g::choose_scene(path, "spot", "fog", o).medium, "fog");
  o.light_given = false;
  o.camera = "cam";
  c = g::choose_scene(path, "spot", "fog", o);
  expect_near3(c.scene.camera.eye, {0, 1, 5}, kTol, "--camera cam");
  EXPECT_DOUBLE_EQ(c.scene.camera.fov_y, 0.8);
  o.camera = "1,2,3,4,5,6,90";
  c = g::choose_scene(path, "spot", "fog", o);
  expect_near3(c.scene.camera.target, {4, 5, 6}, 0.0, "--camera e,t,fov");
  EXPECT_NEAR(c.scene.camera.fov_y, kPi / 2, 1e-15);
  o.camera = "1,2,3,4,5,6";
  EXPECT_THROW(g::choose_scene(path, "spot", "fog", o), g::SceneError);
  o.camera.clear();
  o.sun = "0,-1,1,5";
  c = g::choose_scene(path, "spot", "fog", o);
  EXPECT_EQ(c.light, "directional");
  expect_near3(c.scene.directional.direction, glm::normalize(glm::dvec3(0, -1, 1)), 1e-15, "--sun");
  EXPECT_DOUBLE_EQ(c.scene.directional.intensity.y, 5.0);
  o.sun = "0,0,0";
  EXPECT_THROW(g::choose_scene(path, "spot", "fog", o), g::SceneError);
  o.sun = "0,-1,0,1e300";  // an irradiance the float pipeline would turn into inf
  EXPECT_THROW(g::choose_scene(path, "spot", "fog", o), g::SceneError);
  o.sun.clear();
  o.camera = "1e300,0,0,0,0,0,60";
  EXPECT_THROW(g::choose_scene(path, "spot", "fog", o), g::SceneError);
}

}  // namespace
