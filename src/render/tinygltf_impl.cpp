// SPDX-License-Identifier: Apache-2.0
// The one translation unit that compiles Debian's header-only TinyGLTF (libtinygltf-dev): geometry
// only, so no image decoding or writing (no stb_image) and no reading of image files.
#define TINYGLTF_IMPLEMENTATION
// (TINYGLTF_NO_STB_IMAGE, _NO_STB_IMAGE_WRITE, _NO_EXTERNAL_IMAGE: gltf.cmake, for every file of the library)
#include <tiny_gltf.h>
