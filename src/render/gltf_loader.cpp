// SPDX-License-Identifier: Apache-2.0
// glTF 2.0 loader (see gltf_loader.h): TinyGLTF parses, this file validates and flattens.
#include "gltf_loader.h"

#include "cli_parse.h"
#include "gltf_schema.h"
#include "media/khr_lights.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

namespace media::render::gltf {

namespace {

// A load failure: the message without the file name (load_gltf prefixes it).
struct Bad {
  std::string what;
};

constexpr int kMaxDepth = 1024;                 // node nesting (no real file comes close)
// Beyond these the float GPU pipeline overflows or loses the scene (squared distances of 1e7 m
// stay far inside float; photometric intensities of real sources stay below ~1e9 cd or lux).
constexpr double kMaxCoordinate = 1e7;   // |world coordinate| [m]
constexpr double kMaxIntensity = 1e10;   // cd or lux
constexpr std::uint64_t kMaxNodeVisits = 200'000;  // node instances after instancing

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

bool finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// A geometry-only load: images are neither decoded nor kept.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// A validated accessor: element i starts at data + i * stride.
struct View {
  const unsigned char* data = nullptr;
  std::size_t stride = 0, count = 0;
  int component = 0, type = 0;
};

std::size_t component_size(int c) {
  switch (c) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
    default: return 0;
  }
}

std::size_t component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

// Accessor `index` (`what` names its use), checked to lie inside its bufferView and buffer.
View view_of(const tinygltf::Model& m, int index, const std::string& what) {
  const std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
  if (index < 0 || std::size_t(index) >= m.accessors.size()) {
    throw Bad{what + " names accessor " + std::to_string(index) + " of " + std::to_string(m.accessors.size())};
  }
  const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
  if (a.sparse.isSparse) throw Bad{name + ": sparse accessors are not supported"};
  const std::size_t csize = component_size(a.componentType), ncomp = component_count(a.type);
  if (csize == 0 || ncomp == 0) throw Bad{name + ": bad componentType " + std::to_string(a.componentType) + " or type"};
  if (a.bufferView < 0 || std::size_t(a.bufferView) >= m.bufferViews.size()) {
    throw Bad{name + ": bufferView " + std::to_string(a.bufferView) + " does not exist"};
  }
  const tinygltf::BufferView& bv = m.bufferViews[std::size_t(a.bufferView)];
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= m.buffers.size()) {
    throw Bad{name + ": buffer " + std::to_string(bv.buffer) + " does not exist"};
  }
  const tinygltf::Buffer& b = m.buffers[std::size_t(bv.buffer)];
  const std::uint64_t elem = csize * ncomp, stride = bv.byteStride ? bv.byteStride : elem;
  if (stride < elem) throw Bad{name + ": byteStride " + std::to_string(bv.byteStride) + " is below the element size"};
  if (std::uint64_t(bv.byteOffset) + bv.byteLength > b.data.size()) {
    throw Bad{name + ": bufferView " + std::to_string(a.bufferView) + " runs past its buffer (" +
              std::to_string(b.data.size()) + " bytes)"};
  }
  if (a.count > (std::uint64_t(1) << 32)) throw Bad{name + ": count " + std::to_string(a.count) + " is too large"};
  const std::uint64_t end = a.count == 0 ? 0 : a.byteOffset + (a.count - 1) * stride + elem;
  if (end > bv.byteLength) {
    throw Bad{name + ": " + std::to_string(a.count) + " elements run past bufferView " +
              std::to_string(a.bufferView) + " (" + std::to_string(bv.byteLength) + " bytes)"};
  }
  View v;
  v.data = b.data.data() + bv.byteOffset + a.byteOffset;
  v.stride = stride;
  v.count = a.count;
  v.component = a.componentType;
  v.type = a.type;
  return v;
}

std::vector<glm::dvec3> read_vec3(const tinygltf::Model& m, int index, const std::string& what) {
  const View v = view_of(m, index, what);
  if (v.component != TINYGLTF_COMPONENT_TYPE_FLOAT || v.type != TINYGLTF_TYPE_VEC3) {
    throw Bad{"accessor " + std::to_string(index) + " (" + what + "): expected FLOAT VEC3"};
  }
  std::vector<glm::dvec3> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    float f[3];
    std::memcpy(f, v.data + i * v.stride, sizeof f);
    out[i] = glm::dvec3(f[0], f[1], f[2]);
    if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y) || !std::isfinite(out[i].z)) {
      throw Bad{"accessor " + std::to_string(index) + " (" + what + ") element " + std::to_string(i) +
                " is not finite (" + num(out[i].x) + ", " + num(out[i].y) + ", " + num(out[i].z) + ")"};
    }
  }
  return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& m, int index, const std::string& what,
                                        std::size_t vertex_count) {
  const View v = view_of(m, index, what);
  if (v.type != TINYGLTF_TYPE_SCALAR || (v.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                         v.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                         v.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    throw Bad{"accessor " + std::to_string(index) + " (" + what + "): expected unsigned byte/short/int scalars"};
  }
  std::vector<std::uint32_t> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    const unsigned char* p = v.data + i * v.stride;
    std::uint32_t k = 0;
    if (v.component == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      k = *p;
    } else if (v.component == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      std::uint16_t s;
      std::memcpy(&s, p, 2);
      k = s;
    } else {
      std::memcpy(&k, p, 4);
    }
    if (k >= vertex_count) {
      throw Bad{"accessor " + std::to_string(index) + " (" + what + ") index " + std::to_string(i) + " is " +
                std::to_string(k) + ", out of range for " + std::to_string(vertex_count) + " vertices"};
    }
    out[i] = k;
  }
  return out;
}

// The node's local transform: its matrix, or T·R·S.
glm::dmat4 local_transform(const tinygltf::Node& n, int index) {
  const std::string name = "node " + std::to_string(index);
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16 || !finite(n.matrix)) throw Bad{name + ": matrix must be 16 finite numbers"};
    return glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
  }
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (!n.translation.empty()) {
    if (n.translation.size() != 3 || !finite(n.translation)) throw Bad{name + ": translation must be 3 finite numbers"};
    t = glm::translate(glm::dmat4(1.0), glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  }
  if (!n.rotation.empty()) {
    if (n.rotation.size() != 4 || !finite(n.rotation)) throw Bad{name + ": rotation must be 4 finite numbers"};
    glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF: x, y, z, w
    const double len = glm::length(q);
    if (!(len > 1e-12)) throw Bad{name + ": rotation quaternion has zero length"};
    r = glm::mat4_cast(q / len);
  }
  if (!n.scale.empty()) {
    if (n.scale.size() != 3 || !finite(n.scale)) throw Bad{name + ": scale must be 3 finite numbers"};
    s = glm::scale(glm::dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  }
  return t * r * s;
}

glm::dvec3 albedo_of(const tinygltf::Model& m, int material, const std::string& where) {
  if (material < 0) return glm::dvec3(1.0);  // the specification's default material
  if (std::size_t(material) >= m.materials.size()) {
    throw Bad{where + ": material " + std::to_string(material) + " does not exist"};
  }
  const std::vector<double>& c = m.materials[std::size_t(material)].pbrMetallicRoughness.baseColorFactor;
  if (c.size() != 4 || !finite(c)) throw Bad{"material " + std::to_string(material) + ": baseColorFactor must be 4 finite numbers"};
  return glm::clamp(glm::dvec3(c[0], c[1], c[2]), 0.0, 1.0);
}

const char* mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_STRIP: return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN: return "TRIANGLE_FAN";
    default: return "unknown";
  }
}

glm::dvec3 unit_or_throw(glm::dvec3 v, const std::string& what) {
  const double l = glm::length(v);
  if (!(l > 1e-300) || !std::isfinite(l)) throw Bad{what + " has no direction (degenerate transform)"};
  return v / l;
}

class Flattener {
 public:
  Flattener(const tinygltf::Model& m, GltfScene& out, const LoadOptions& o)
      : m_(m), out_(out), opt_(o), on_path_(m.nodes.size(), 0) {}

  void node(int index, const glm::dmat4& parent, int depth) {
    if (index < 0 || std::size_t(index) >= m_.nodes.size()) {
      throw Bad{"node " + std::to_string(index) + " does not exist (" + std::to_string(m_.nodes.size()) + " nodes)"};
    }
    if (on_path_[std::size_t(index)]) throw Bad{"node " + std::to_string(index) + " is its own ancestor (a cycle)"};
    if (depth > kMaxDepth) throw Bad{"the node hierarchy is deeper than " + std::to_string(kMaxDepth)};
    if (++visits_ > kMaxNodeVisits) throw Bad{"more than " + std::to_string(kMaxNodeVisits) + " node instances"};
    const tinygltf::Node& n = m_.nodes[std::size_t(index)];
    const glm::dmat4 world = parent * local_transform(n, index);
    for (int k = 0; k < 4; ++k) {
      for (int j = 0; j < 4; ++j) {
        if (!std::isfinite(world[k][j])) throw Bad{"node " + std::to_string(index) + ": its world transform overflows"};
      }
    }
    if (n.mesh >= 0) mesh(n.mesh, world, index);
    if (n.mesh < -1 || (n.mesh >= 0 && std::size_t(n.mesh) >= m_.meshes.size())) {
      throw Bad{"node " + std::to_string(index) + ": mesh " + std::to_string(n.mesh) + " does not exist"};
    }
    if (n.camera != -1) camera(n.camera, world, index);
    light(n, world, index);
    on_path_[std::size_t(index)] = 1;
    for (int c : n.children) node(c, world, depth + 1);
    on_path_[std::size_t(index)] = 0;
  }

 private:
  void mesh(int index, const glm::dmat4& world, int node_index) {
    if (std::size_t(index) >= m_.meshes.size()) {
      throw Bad{"node " + std::to_string(node_index) + ": mesh " + std::to_string(index) + " does not exist"};
    }
    const tinygltf::Mesh& me = m_.meshes[std::size_t(index)];
    for (std::size_t p = 0; p < me.primitives.size(); ++p) {
      primitive(me.primitives[p], world, "mesh " + std::to_string(index) + " primitive " + std::to_string(p));
    }
  }

  void primitive(const tinygltf::Primitive& pr, const glm::dmat4& world, const std::string& where) {
    const int mode = pr.mode < 0 ? TINYGLTF_MODE_TRIANGLES : pr.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES) {
      const std::string note = where + ": mode " + mode_name(mode) + " (" + std::to_string(mode) +
                               ") skipped (only TRIANGLES are rendered)";
      if (std::find(out_.notes.begin(), out_.notes.end(), note) == out_.notes.end()) out_.notes.push_back(note);
      return;
    }
    if (pr.extensions.count("KHR_draco_mesh_compression")) {
      throw Bad{where + ": KHR_draco_mesh_compression is not supported"};
    }
    const auto pos_it = pr.attributes.find("POSITION");
    if (pos_it == pr.attributes.end()) throw Bad{where + " has no POSITION attribute"};
    const std::vector<glm::dvec3> pos = read_vec3(m_, pos_it->second, where + " POSITION");
    std::vector<glm::dvec3> nrm;
    if (const auto it = pr.attributes.find("NORMAL"); it != pr.attributes.end()) {
      nrm = read_vec3(m_, it->second, where + " NORMAL");
      if (nrm.size() != pos.size()) {
        throw Bad{where + ": NORMAL has " + std::to_string(nrm.size()) + " elements, POSITION " + std::to_string(pos.size())};
      }
    }
    std::vector<std::uint32_t> idx;
    if (pr.indices >= 0) {
      idx = read_indices(m_, pr.indices, where + " indices", pos.size());
    } else {
      idx.resize(pos.size());
      for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
    }
    if (idx.size() % 3 != 0) throw Bad{where + ": " + std::to_string(idx.size()) + " indices is not a whole number of triangles"};
    triangles_ += idx.size() / 3;
    if (triangles_ > opt_.max_triangles) {
      throw Bad{"more than " + std::to_string(opt_.max_triangles) + " triangles after instancing"};
    }
    const glm::dvec3 albedo = albedo_of(m_, pr.material, where);
    emit(pos, nrm, idx, world, albedo, where);
  }

  void emit(const std::vector<glm::dvec3>& pos, const std::vector<glm::dvec3>& nrm, const std::vector<std::uint32_t>& idx,
            const glm::dmat4& world, glm::dvec3 albedo, const std::string& where) {
    const glm::dmat3 m3(world);
    const double det = glm::determinant(m3);
    const glm::dmat3 nmat = std::abs(det) > 1e-300 ? glm::transpose(glm::inverse(m3)) : m3;
    const bool flip = det < 0.0;  // a mirroring transform reverses the winding
    std::vector<glm::dvec3> wp(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) {
      wp[i] = glm::dvec3(world * glm::dvec4(pos[i], 1.0));
      if (!(glm::all(glm::lessThanEqual(glm::abs(wp[i]), glm::dvec3(kMaxCoordinate))))) {
        throw Bad{where + ": vertex " + std::to_string(i) + " lies at (" + num(wp[i].x) + ", " + num(wp[i].y) + ", " +
                  num(wp[i].z) + "), beyond " + num(kMaxCoordinate) + " m"};
      }
    }
    TriangleMesh& mesh = out_.mesh;
    const glm::vec3 a(albedo);
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      std::uint32_t k[3] = {idx[t], idx[t + 1], idx[t + 2]};
      if (flip) std::swap(k[1], k[2]);
      const glm::dvec3 face = glm::cross(wp[k[1]] - wp[k[0]], wp[k[2]] - wp[k[0]]);
      const double fl = glm::length(face);
      const glm::dvec3 fn = fl > 0.0 ? face / fl : glm::dvec3(0.0, 1.0, 0.0);
      const auto base = std::uint32_t(mesh.vertices.size());
      for (int j = 0; j < 3; ++j) {
        glm::dvec3 n = fn;
        if (!nrm.empty()) {
          const glm::dvec3 w = nmat * nrm[k[j]];
          const double l = glm::length(w);
          if (l > 1e-12 && std::isfinite(l)) n = w / l;
        }
        mesh.vertices.push_back({glm::vec3(wp[k[j]]), glm::vec3(n), a});
        mesh.indices.push_back(base + std::uint32_t(j));
      }
    }
  }

  void camera(int index, const glm::dmat4& world, int node_index) {
    if (index < 0 || std::size_t(index) >= m_.cameras.size()) {
      throw Bad{"node " + std::to_string(node_index) + ": camera " + std::to_string(index) + " does not exist"};
    }
    const tinygltf::Camera& c = m_.cameras[std::size_t(index)];
    const std::string name = c.name.empty() ? "camera " + std::to_string(index) : c.name;
    if (c.type != "perspective") {
      out_.notes.push_back("camera '" + name + "': type '" + c.type + "' skipped (only perspective cameras)");
      return;
    }
    const tinygltf::PerspectiveCamera& p = c.perspective;
    if (!(p.yfov > 0.0 && p.yfov < 3.14159265358979)) throw Bad{"camera '" + name + "': yfov " + num(p.yfov) + " is not in (0, pi)"};
    if (!(p.znear > 0.0 && std::isfinite(p.znear))) throw Bad{"camera '" + name + "': znear " + num(p.znear) + " is not positive"};
    if (!(p.zfar == 0.0 || (p.zfar > p.znear && std::isfinite(p.zfar)))) {
      throw Bad{"camera '" + name + "': zfar " + num(p.zfar) + " is not above znear"};
    }
    GltfCamera g;
    g.name = name;
    g.eye = glm::dvec3(world * glm::dvec4(0, 0, 0, 1));
    if (!glm::all(glm::lessThanEqual(glm::abs(g.eye), glm::dvec3(kMaxCoordinate)))) {
      throw Bad{"camera '" + name + "': its position lies beyond " + num(kMaxCoordinate) + " m"};
    }
    g.forward = unit_or_throw(glm::dvec3(world * glm::dvec4(0, 0, -1, 0)), "camera '" + name + "'");
    g.up = unit_or_throw(glm::dvec3(world * glm::dvec4(0, 1, 0, 0)), "camera '" + name + "'");
    g.yfov = p.yfov;
    g.znear = p.znear;
    g.zfar = p.zfar == 0.0 ? HUGE_VAL : p.zfar;
    out_.cameras.push_back(g);
  }

  void light(const tinygltf::Node& n, const glm::dmat4& world, int node_index) {
    const auto it = n.extensions.find("KHR_lights_punctual");
    if (it == n.extensions.end()) return;
    const tinygltf::Value& li = it->second.Get("light");
    if (!li.IsNumber() && !li.IsInt()) throw Bad{"node " + std::to_string(node_index) + ": KHR_lights_punctual.light is not a number"};
    const double k = li.GetNumberAsDouble();
    if (!(k >= 0.0 && k < double(m_.lights.size()) && k == std::floor(k))) {
      throw Bad{"node " + std::to_string(node_index) + ": light " + num(k) + " does not exist (" +
                std::to_string(m_.lights.size()) + " lights)"};
    }
    const tinygltf::Light& l = m_.lights[std::size_t(k)];
    KhrLight g;
    g.name = l.name.empty() ? "light " + std::to_string(std::size_t(k)) : l.name;
    const std::string name = "light '" + g.name + "'";
    if (l.type == "directional") g.type = KhrLightType::directional;
    else if (l.type == "point") g.type = KhrLightType::point;
    else if (l.type == "spot") g.type = KhrLightType::spot;
    else throw Bad{name + ": type '" + l.type + "' is not directional, point or spot"};
    if (!l.color.empty()) {
      if (l.color.size() != 3 || !finite(l.color) || *std::min_element(l.color.begin(), l.color.end()) < 0.0) {
        throw Bad{name + ": color must be 3 finite numbers >= 0"};
      }
      g.color = Rgb(l.color[0], l.color[1], l.color[2]);
    }
    if (!(l.intensity >= 0.0 && l.intensity <= kMaxIntensity)) {
      throw Bad{name + ": intensity " + num(l.intensity) + " is not in [0, " + num(kMaxIntensity) + "]"};
    }
    g.intensity = l.intensity;
    if (!(l.range >= 0.0 && std::isfinite(l.range))) throw Bad{name + ": range " + num(l.range) + " is not > 0"};
    g.range = l.range == 0.0 ? HUGE_VAL : l.range;  // TinyGLTF's 0 = absent = infinite
    if (g.type == KhrLightType::spot) {
      const double in = l.spot.innerConeAngle, out = l.spot.outerConeAngle;
      if (!(in >= 0.0 && in < out && out <= 0.5 * 3.14159265358979323846 + 1e-12)) {
        throw Bad{name + ": cone angles inner " + num(in) + ", outer " + num(out) + " need 0 <= inner < outer <= pi/2"};
      }
      g.inner_cone = in;
      g.outer_cone = out;
    }
    g.position = glm::dvec3(world * glm::dvec4(0, 0, 0, 1));
    if (!glm::all(glm::lessThanEqual(glm::abs(g.position), glm::dvec3(kMaxCoordinate)))) {
      throw Bad{name + ": its position lies beyond " + num(kMaxCoordinate) + " m"};
    }
    g.direction = unit_or_throw(glm::dvec3(world * glm::dvec4(0, 0, -1, 0)), name);
    out_.lights.push_back(g);
  }

  const tinygltf::Model& m_;
  GltfScene& out_;
  const LoadOptions& opt_;
  std::vector<char> on_path_;
  std::uint64_t visits_ = 0, triangles_ = 0;
};

// Extensions whose absence from this loader leaves the geometry, colours, cameras and lights right.
bool harmless_required(const std::string& e) {
  return e == "KHR_lights_punctual" || e.rfind("KHR_materials_", 0) == 0 || e == "KHR_texture_transform";
}

std::string medium_from_extras(const tinygltf::Model& m, int scene, const std::filesystem::path& folder) {
  for (const tinygltf::Value* extras : {&m.scenes[std::size_t(scene)].extras, &m.asset.extras}) {
    if (!extras->IsObject() || !extras->Has("polyvol_medium")) continue;
    const tinygltf::Value& v = extras->Get("polyvol_medium");
    if (!v.IsString() || v.Get<std::string>().empty()) throw Bad{"extras.polyvol_medium must be a file name"};
    const std::filesystem::path p = folder / v.Get<std::string>();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) throw Bad{"extras.polyvol_medium '" + p.string() + "' is not a file"};
    return p.string();
  }
  return {};
}

void load_into(const std::string& path, const LoadOptions& options, GltfScene& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Bad{"not a readable file"};
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".gltf" && ext != ".glb") throw Bad{"expected a .gltf or .glb file"};
  if (const std::string p = check_gltf_json(path, harmless_required); !p.empty()) throw Bad{p};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  tinygltf::Model m;
  std::string err, warn;
  bool ok = false;
  try {
    ok = ext == ".glb" ? loader.LoadBinaryFromFile(&m, &err, &warn, path) : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  } catch (const std::exception& e) {  // nlohmann's type errors on wrong JSON types
    throw Bad{std::string("malformed glTF: ") + e.what()};
  }
  if (!ok) throw Bad{err.empty() ? "TinyGLTF failed without a message" : err};
  for (const std::string& e : m.extensionsRequired) {
    if (!harmless_required(e)) throw Bad{"requires extension " + e + ", which is not supported"};
  }
  if (m.scenes.empty()) throw Bad{"the file has no scene"};
  const int scene = m.defaultScene < 0 ? 0 : m.defaultScene;
  if (std::size_t(scene) >= m.scenes.size()) {
    throw Bad{"scene " + std::to_string(scene) + " does not exist (" + std::to_string(m.scenes.size()) + " scenes)"};
  }
  Flattener f(m, out, options);
  for (int root : m.scenes[std::size_t(scene)].nodes) f.node(root, glm::dmat4(1.0), 0);
  if (out.mesh.indices.empty()) {
    std::string skipped;
    for (const std::string& n : out.notes) skipped += (skipped.empty() ? " (" : "; ") + n;
    throw Bad{"scene " + std::to_string(scene) + " has no triangles to render" + (skipped.empty() ? "" : skipped + ")")};
  }
  out.medium_path = medium_from_extras(m, scene, fs::path(path).parent_path());
}

}  // namespace

Result<GltfScene> load_gltf(const std::string& path, const LoadOptions& options) {
  GltfScene out;
  out.file = path;
  try {
    load_into(path, options, out);
  } catch (const Bad& b) {
    std::string m = media::cli::one_line(path + ": " + b.what);  // names from the file may hold newlines
    while (!m.empty() && m.back() == ' ') m.pop_back();              // TinyGLTF ends its lines with one
    return Error{ErrorCode::invalid_data, m};
  } catch (const std::bad_alloc&) {
    return Error{ErrorCode::invalid_data, path + ": out of memory while loading"};
  } catch (const std::exception& e) {
    return Error{ErrorCode::invalid_data, media::cli::one_line(path + ": " + e.what())};
  }
  return out;
}

LightSetup light_from_khr(const KhrLight& k) {
  LightSetup l;
  const std::optional<double> range = std::isfinite(k.range) ? std::optional<double>(k.range) : std::nullopt;
  switch (k.type) {
    case KhrLightType::directional: {
      const khr::GltfDirectionalLight d = khr::directional_from_gltf(k.color, k.intensity, k.direction);
      l.kind = LightKind::directional;
      l.intensity = d.irradiance;
      l.direction = d.direction;
      break;
    }
    case KhrLightType::point: {
      const khr::GltfPointLight p = khr::point_from_gltf(k.color, k.intensity, range, k.position);
      l.kind = LightKind::omni;
      l.position = p.light.position;
      l.intensity = p.light.intensity;
      l.attenuation = p.attenuation;
      l.range = p.range;
      break;
    }
    case KhrLightType::spot: {
      const SpotLight s =
          khr::spot_from_gltf(k.color, k.intensity, range, k.inner_cone, k.outer_cone, k.position, k.direction);
      l.kind = LightKind::spot;
      l.position = s.position;
      l.direction = s.axis;
      l.intensity = s.intensity;
      l.cos_outer = s.cos_outer;
      l.cos_inner = s.cos_inner;
      l.falloff = s.falloff;
      l.attenuation = s.attenuation;
      l.range = s.range;
      break;
    }
  }
  return l;
}

}  // namespace media::render::gltf
