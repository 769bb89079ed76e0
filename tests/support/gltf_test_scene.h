// SPDX-License-Identifier: Apache-2.0
// A small glTF 2.0 scene written by the tests themselves (tests/gltf_*_test.cpp): JSON plus one
// binary buffer, as a .gltf with a .bin beside it or as one .glb, so every expected value is
// known in closed form.
#ifndef POLYVOL_TESTS_GLTF_TEST_SCENE_H
#define POLYVOL_TESTS_GLTF_TEST_SCENE_H

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace polyvol_test {

// A buffer being assembled: appends little-endian data 4-byte aligned, returns byte offsets.
struct BinBuilder {
  std::vector<unsigned char> bytes;
  std::size_t add(const void* p, std::size_t n) {
    while (bytes.size() % 4) bytes.push_back(0);
    const std::size_t at = bytes.size();
    bytes.insert(bytes.end(), static_cast<const unsigned char*>(p), static_cast<const unsigned char*>(p) + n);
    return at;
  }
};

// Adds a bufferView + accessor for `data` (count elements of `type`, componentType `ctype`).
inline int add_accessor(nlohmann::json& j, BinBuilder& bin, const void* data, std::size_t bytes, int ctype,
                        const char* type, std::size_t count) {
  const std::size_t off = bin.add(data, bytes);
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}});
  j["accessors"].push_back({{"bufferView", int(j["bufferViews"].size()) - 1},
                            {"componentType", ctype},
                            {"type", type},
                            {"count", count}});
  return int(j["accessors"].size()) - 1;
}

inline void write_bytes(const std::filesystem::path& p, const void* data, std::size_t n) {
  std::ofstream f(p, std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(n));
}

// Writes j (its buffer 0 = bin) as `stem`.gltf + `stem`.bin in `dir`; returns the .gltf path.
inline std::string write_gltf(const std::filesystem::path& dir, const std::string& stem, nlohmann::json j,
                              const BinBuilder& bin) {
  j["asset"] = {{"version", "2.0"}};
  j["buffers"] = nlohmann::json::array({{{"uri", stem + ".bin"}, {"byteLength", bin.bytes.size()}}});
  write_bytes(dir / (stem + ".bin"), bin.bytes.data(), bin.bytes.size());
  const std::string text = j.dump(1);
  write_bytes(dir / (stem + ".gltf"), text.data(), text.size());
  return (dir / (stem + ".gltf")).string();
}

// Writes j as one `stem`.glb (GLB 2: header, JSON chunk, BIN chunk); returns its path.
inline std::string write_glb(const std::filesystem::path& dir, const std::string& stem, nlohmann::json j,
                             const BinBuilder& bin) {
  j["asset"] = {{"version", "2.0"}};
  std::vector<unsigned char> b = bin.bytes;
  while (b.size() % 4) b.push_back(0);
  j["buffers"] = nlohmann::json::array({{{"byteLength", b.size()}}});
  std::string text = j.dump();
  while (text.size() % 4) text += ' ';
  std::vector<unsigned char> out;
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back((unsigned char)(v >> (8 * i)));
  };
  u32(0x46546C67u);  // "glTF"
  u32(2);
  u32(std::uint32_t(12 + 8 + text.size() + 8 + b.size()));
  u32(std::uint32_t(text.size()));
  u32(0x4E4F534Au);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  u32(std::uint32_t(b.size()));
  u32(0x004E4942u);  // "BIN\0"
  out.insert(out.end(), b.begin(), b.end());
  write_bytes(dir / (stem + ".glb"), out.data(), out.size());
  return (dir / (stem + ".glb")).string();
}

// A fresh, empty folder under the system's temporary directory.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("polyvol_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A 10 m floor at y = 0 and a triangle at y = 1 above it; a camera "view" at (0, 2, 8) looking
// down −z; the three KHR_lights_punctual types: spot "lamp" at (0, 4, 0) looking down (inner 0.3,
// outer 0.6 rad, range 4.5: the floor is 4 below it, the outer cone meets it 4.85 away, so the
// range window cuts the cone's footprint), point "bulb" at (1, 2.5, −1) with range 5 (the floor's
// far corners are ~8.8 away, the eye ~9.1), directional "sun" (through a two-level node hierarchy).
inline std::string write_room(const std::filesystem::path& dir) {
  polyvol_test::BinBuilder bin;
  nlohmann::json j;
  const float floor_v[12] = {-5, 0, 5, 5, 0, 5, 5, 0, -5, -5, 0, -5};
  const std::uint32_t floor_i[6] = {0, 1, 2, 0, 2, 3};
  const float box_v[9] = {0, 1, 0, 1, 1, 0, 0, 1, -1};  // one triangle facing up at y = 1 (its winding: +y)
  const int fp = polyvol_test::add_accessor(j, bin, floor_v, sizeof floor_v, 5126, "VEC3", 4);
  const int fi = polyvol_test::add_accessor(j, bin, floor_i, sizeof floor_i, 5125, "SCALAR", 6);
  const int bp = polyvol_test::add_accessor(j, bin, box_v, sizeof box_v, 5126, "VEC3", 3);
  j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", fp}}}, {"indices", fi}}, {{"attributes", {{"POSITION", bp}}}}}}}};
  const double s = std::sqrt(0.5);
  j["cameras"] = {{{"type", "perspective"}, {"name", "view"}, {"perspective", {{"yfov", 0.9}, {"znear", 0.05}}}}};
  j["extensions"]["KHR_lights_punctual"]["lights"] = {
      {{"type", "spot"}, {"name", "lamp"}, {"intensity", 683.0 * 20}, {"range", 4.5},
       {"spot", {{"innerConeAngle", 0.3}, {"outerConeAngle", 0.6}}}},
      {{"type", "point"}, {"name", "bulb"}, {"intensity", 683.0 * 10}, {"range", 5.0}},
      {{"type", "directional"}, {"name", "sun"}, {"color", {1.0, 0.9, 0.8}}, {"intensity", 683.0 * 3}}};
  j["nodes"] = {{{"mesh", 0}},
                {{"translation", {0, 2, 8}}, {"camera", 0}},
                {{"translation", {0, 4, 0}}, {"rotation", {-s, 0, 0, s}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
                {{"translation", {1, 2.5, -1}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
                // the sun: a parent rotation −60° about x under a child rotation 20° about y
                {{"rotation", {-0.5, 0, 0, std::sqrt(0.75)}}, {"children", {4}}},
                {{"rotation", {0, std::sin(0.1745329), 0, std::cos(0.1745329)}}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}}};
  j["scenes"] = {{{"nodes", {0, 1, 2, 3, 5}}}};
  return polyvol_test::write_glb(dir, "room", j, bin);
}

}  // namespace polyvol_test

#endif  // POLYVOL_TESTS_GLTF_TEST_SCENE_H
