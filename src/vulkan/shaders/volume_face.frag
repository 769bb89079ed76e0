// SPDX-License-Identifier: Apache-2.0
// A light-volume fragment (volume_face_main.glsl): the medium table's in-scatter.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "volume_face_main.glsl"
