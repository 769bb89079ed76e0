// SPDX-License-Identifier: Apache-2.0
// The stencil resolve (volume_resolve_main.glsl): the medium table's in-scatter.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_resolve_main.glsl"
