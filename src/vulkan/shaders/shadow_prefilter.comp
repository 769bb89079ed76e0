// SPDX-License-Identifier: Apache-2.0
// Shadow-map pre-filter pass, 2D-array source (cube, cascaded, and the second pass); see
// shadow_prefilter_body.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "shadow_prefilter_body.glsl"
