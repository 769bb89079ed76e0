// SPDX-License-Identifier: Apache-2.0
// The adaptive mesh's indices pass; see volume_adaptive_body.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#define ADAPTIVE_INDICES 1
#include "volume_adaptive_body.glsl"
