// SPDX-License-Identifier: Apache-2.0
// The adaptive mesh's refine cube pass; see volume_adaptive_body.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#define ADAPTIVE_REFINE 1
#define VOLUME_CUBE 1
#include "volume_adaptive_body.glsl"
