// SPDX-License-Identifier: Apache-2.0
// Light-volume vertices of a simple (2D) shadow map; see volume_vertices_body.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_vertices_body.glsl"
