// SPDX-License-Identifier: Apache-2.0
// end_accumulation: upsampling only (upsample_body.glsl).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "upsample_body.glsl"
