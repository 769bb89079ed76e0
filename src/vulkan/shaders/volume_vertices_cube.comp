// SPDX-License-Identifier: Apache-2.0
// Light-volume vertices of a cube shadow map (a 2D-array view of its 6 faces).
#version 450
#extension GL_GOOGLE_include_directive : require
#define VOLUME_CUBE 1
#include "volume_vertices_body.glsl"
