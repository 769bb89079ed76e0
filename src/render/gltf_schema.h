// SPDX-License-Identifier: Apache-2.0
// The JSON check the glTF loader (gltf_loader.h) runs before TinyGLTF: TinyGLTF silently ignores a
// property of the wrong JSON type (a mesh's "primitives" given as an object, a "scale" given as a
// string, an extension that is not an object) and fails on required extensions it cannot decode
// with a message about a buffer.  This check reads the JSON (of a .gltf, or a .glb's JSON chunk)
// and names the first such problem.
#ifndef POLYVOL_SRC_RENDER_GLTF_SCHEMA_H
#define POLYVOL_SRC_RENDER_GLTF_SCHEMA_H

#include <string>

namespace media::render::gltf {

// Empty when the JSON is well typed; else one line naming the property path and the problem, e.g.
// "meshes[0].primitives must be an array (it is an object)".  Checks, for the properties of the
// glTF 2.0 schema that are typed the same wherever they appear: arrays (scenes, nodes, meshes,
// primitives, children, …), objects (asset, attributes, pbrMetallicRoughness, perspective, …),
// non-negative integers (indices, buffer, bufferView, byteOffset, count, mesh, camera, index, …),
// strings (name, uri, type, …), numbers and number arrays (matrix, translation, baseColorFactor,
// yfov, intensity, …), *Texture references (objects with an integer index), and that every
// "extensions" value is an object of objects; "extras" are free.  Also refuses required
// extensions (extensionsRequired) outside `supported` (a predicate on the name).
// `path` is the file (.gltf: the whole file is JSON; .glb: its first chunk); a file that cannot
// be read or split returns empty (the loader then reports what TinyGLTF says).
std::string check_gltf_json(const std::string& path, bool (*supported)(const std::string& extension));

}  // namespace media::render::gltf

#endif  // POLYVOL_SRC_RENDER_GLTF_SCHEMA_H
