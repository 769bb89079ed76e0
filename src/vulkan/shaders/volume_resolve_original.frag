// SPDX-License-Identifier: Apache-2.0
// The stencil resolve (volume_resolve_main.glsl) reading the original library's per-light table
// (InscatterTable::original_per_light) — the same L_s as volume_face_original.frag.
#version 450
#extension GL_GOOGLE_include_directive : require
#define POLYVOL_ORIGINAL_TABLE 1
#include "volume_resolve_main.glsl"
