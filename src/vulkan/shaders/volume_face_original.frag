// SPDX-License-Identifier: Apache-2.0
// A light-volume fragment (volume_face_main.glsl) reading the original library's per-light table
// (InscatterTable::original_per_light, original_table.comp) instead of the medium table.
#version 450
#extension GL_GOOGLE_include_directive : require
#define POLYVOL_ORIGINAL_TABLE 1
#include "volume_face_main.glsl"
