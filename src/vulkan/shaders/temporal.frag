// SPDX-License-Identifier: Apache-2.0
// end_accumulation: upsampling + temporal filter (upsample_body.glsl).
#version 450
#extension GL_GOOGLE_include_directive : require
#define TEMPORAL 1
#include "upsample_body.glsl"
