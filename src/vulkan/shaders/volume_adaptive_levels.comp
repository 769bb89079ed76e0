// SPDX-License-Identifier: Apache-2.0
// The adaptive mesh's levels pass; see volume_adaptive_body.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#define ADAPTIVE_LEVELS 1
#include "volume_adaptive_body.glsl"
