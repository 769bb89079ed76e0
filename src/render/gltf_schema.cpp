// SPDX-License-Identifier: Apache-2.0
// The glTF JSON type check (see gltf_schema.h).
#include "gltf_schema.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>

namespace media::render::gltf {

namespace {

using nlohmann::json;

template <std::size_t N>
bool one_of(std::string_view key, const std::array<std::string_view, N>& names) {
  return std::find(names.begin(), names.end(), key) != names.end();
}

constexpr std::array<std::string_view, 18> kArrays = {
    "scenes", "nodes", "meshes", "primitives", "children", "materials", "accessors", "bufferViews", "buffers",
    "cameras", "images", "textures", "samplers", "skins", "animations", "targets", "extensionsUsed",
    "extensionsRequired"};
constexpr std::array<std::string_view, 7> kObjects = {"asset", "attributes", "pbrMetallicRoughness", "perspective",
                                                      "orthographic", "sparse", "spot"};
constexpr std::array<std::string_view, 20> kIndices = {
    "scene", "indices", "material", "mesh", "camera", "skin", "buffer", "bufferView", "byteOffset", "byteLength",
    "byteStride", "count", "componentType", "mode", "index", "source", "sampler", "texCoord", "light", "magFilter"};
constexpr std::array<std::string_view, 7> kStrings = {"name", "uri", "type", "mimeType", "generator", "version",
                                                      "alphaMode"};
constexpr std::array<std::string_view, 12> kNumbers = {"strength", "metallicFactor", "roughnessFactor", "alphaCutoff",
                                                       "yfov", "znear", "zfar", "aspectRatio", "xmag", "ymag",
                                                       "intensity", "range"};
constexpr std::array<std::string_view, 7> kNumberArrays = {"baseColorFactor", "emissiveFactor", "matrix", "translation",
                                                           "min", "max", "color"};

std::string kind(const json& v) {
  switch (v.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::null: return "null";
    default: return v.dump();  // a number: its value
  }
}

bool index_like(const json& v) {
  if (v.is_number_unsigned()) return true;
  if (v.is_number_integer()) return v.get<std::int64_t>() >= 0;
  return false;
}

bool number_array(const json& v) {
  return v.is_array() && std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); });
}

struct Checker {
  std::string problem;

  bool fail(const std::string& where, const std::string& what, const json& v) {
    problem = where + " must be " + what + " (it is " + kind(v) + ")";
    return false;
  }

  // One property `key` with value v at `where`; then its children.
  bool property(const std::string& key, const json& v, const std::string& where) {
    if (key == "extras") return true;
    if (key == "extensions") {
      if (!v.is_object()) return fail(where, "an object", v);
      for (const auto& [name, ext] : v.items()) {
        if (!ext.is_object()) return fail(where + "." + name, "an object", ext);
        if (!walk(ext, where + "." + name)) return false;
      }
      return true;
    }
    if (key.size() > 7 && key.ends_with("Texture")) {
      if (!v.is_object()) return fail(where, "an object", v);
      if (!v.contains("index")) {
        problem = where + ".index is missing";
        return false;
      }
      if (!index_like(v["index"])) return fail(where + ".index", "a non-negative integer", v["index"]);
    }
    if (one_of(key, kArrays) && !v.is_array()) return fail(where, "an array", v);
    if (one_of(key, kObjects) && !v.is_object()) return fail(where, "an object", v);
    // (A sparse accessor's "indices" is an object, a primitive's an index.)
    if (one_of(key, kIndices) && !index_like(v) && !(key == "indices" && v.is_object())) return fail(where, "a non-negative integer", v);
    if (one_of(key, kStrings) && !v.is_string()) return fail(where, "a string", v);
    if (one_of(key, kNumbers) && !v.is_number()) return fail(where, "a number", v);
    if (one_of(key, kNumberArrays) && !number_array(v)) return fail(where, "an array of numbers", v);
    // A node's scale and rotation are arrays, a texture's scale and KHR_texture_transform's rotation numbers.
    if ((key == "scale" || key == "rotation") && !v.is_number() && !number_array(v)) return fail(where, "a number or an array of numbers", v);
    if (key == "attributes") {
      for (const auto& [name, a] : v.items()) {
        if (!index_like(a)) return fail(where + "." + name, "a non-negative integer", a);
      }
    }
    return walk(v, where);
  }

  bool walk(const json& v, const std::string& where) {
    if (v.is_object()) {
      for (const auto& [key, child] : v.items()) {
        if (!property(key, child, where.empty() ? key : where + "." + key)) return false;
      }
    } else if (v.is_array()) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!walk(v[i], where + "[" + std::to_string(i) + "]")) return false;
      }
    }
    return true;
  }
};

// The JSON text of a .gltf (the file) or a .glb (its first chunk, when it is JSON); empty if the
// file cannot be read or split (TinyGLTF then says why).
std::string json_text(const std::string& path, bool glb) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {};
  if (!glb) return std::string(std::istreambuf_iterator<char>(f), {});
  unsigned char h[20];
  if (!f.read(reinterpret_cast<char*>(h), sizeof h)) return {};
  auto u32 = [&](int at) {
    std::uint32_t v;
    std::memcpy(&v, h + at, 4);
    return v;
  };
  if (std::memcmp(h, "glTF", 4) != 0 || u32(16) != 0x4E4F534Au) return {};
  f.seekg(0, std::ios::end);
  const auto size = std::uint64_t(f.tellg());
  const std::uint64_t len = u32(12);
  if (len + 20 > size) return {};
  std::string text(len, '\0');
  f.seekg(20);
  if (!f.read(text.data(), std::streamsize(len))) return {};
  return text;
}

}  // namespace

std::string check_gltf_json(const std::string& path, bool (*supported)(const std::string&)) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  const std::string text = json_text(path, lower.ends_with(".glb"));
  if (text.empty()) return {};
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return {};  // TinyGLTF reports the parse error
  if (!j.is_object()) return "the top level must be an object (it is " + kind(j) + ")";
  if (j.contains("extensionsRequired") && j["extensionsRequired"].is_array()) {
    for (const json& e : j["extensionsRequired"]) {
      if (e.is_string() && !supported(e.get<std::string>())) {
        return "requires extension " + e.get<std::string>() + ", which is not supported";
      }
    }
  }
  Checker c;
  if (!c.walk(j, "")) return c.problem;
  return {};
}

}  // namespace media::render::gltf
