// SPDX-License-Identifier: Apache-2.0
// Shadow-map pre-filter pass, 2D source (a simple map's first pass); see shadow_prefilter_body.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#define PREFILTER_SRC_2D 1
#include "shadow_prefilter_body.glsl"
