// SPDX-License-Identifier: Apache-2.0
// GLSL-only helpers over media/gpu_structs.h for shaders that read a medium (GpuMedium) and its
// point/spot table (MediumLut::pack_rgba's layout as a sampler2DArray): the one GLSL definition
// of the table fetch and of the σ_s-weighted sums, used by the renderer (src/vulkan/shaders) and
// the GPU tests (tests/gpu).  Not C++: it reads textures.  Include after media/kernels/all.h (or
// the kernels it needs) and media/gpu_structs.h, with
//   GpuMedium medium;                       declared (e.g. a member of a uniform block), and
//   #define MEDIA_GLSL_LUT <sampler name>   when the table is bound (omit for medium-only use).
//
// Filtering.  Both paths follow MediumLut::sample()'s convention: texel centres at (i + 0.5)/n,
// unit x ∈ [0, 1] onto the first..last centre (kernels::lut_uv_from_unit).
//  - hardware: textureLod with a linear, clamp-to-edge sampler; its weights are fixed point with
//    VkPhysicalDeviceLimits::subTexelPrecisionBits fraction bits (Vulkan guarantees 4; desktop
//    GPUs use 8), an error of up to 2^-(bits+1) of the difference between neighbouring texels;
//  - manual (GpuMedium::lut_layout.w & MEDIA_GPU_LUT_MANUAL_BILINEAR): texelFetch of the four
//    texels and fp32 weights from x (n − 1), as MediumLut::sample does in double;
//  - Catmull–Rom (lut_layout.w & MEDIA_GPU_LUT_CATMULL_ROM, a table whose MediumLut::filter() is
//    catmull_rom; it overrides the two above): texelFetch of 4×4 texels with the weights of
//    kernels::lut_cubic_weights, as MediumLut::lookup does in double (16 fetches per RGBA group).
#ifndef MEDIA_GLSL_MEDIUM_TABLE
#define MEDIA_GLSL_MEDIUM_TABLE

// The medium hook of kernels/point_inscatter.h and spot custom falloff: Σ_i σ_s,i,c p_i(μ).
float media_point_sigma_s_phase(int channel, float mu) {
  float sum = 0.0;
  for (int i = 0; i < medium.lut_layout.x; ++i) {
    vec4 s = medium.term_sigma_s[i], p = medium.term_params[i];
    sum += s[channel] * phase_term_evaluate(int(s.w), p.x, p.y, p.z, p.w, mu);
  }
  return sum;
}

#ifdef MEDIA_GLSL_LUT
// Table texels of array layer `layer` at unit coordinates (x, z).
vec4 medium_lut_fetch(int layer, float x, float z) {
  float nx = medium.lut_shape.z, nz = medium.lut_shape.w;
  if ((medium.lut_layout.w & MEDIA_GPU_LUT_CATMULL_ROM) != 0) {
    int fx, fz;
    vec4 wx, wz;
    lut_cubic_weights(x * (nx - 1.0), int(nx), fx, wx.x, wx.y, wx.z, wx.w);
    lut_cubic_weights(z * (nz - 1.0), int(nz), fz, wz.x, wz.y, wz.z, wz.w);
    vec4 sum = vec4(0.0);
    for (int j = 0; j < 4; ++j) {
      vec4 row = vec4(0.0);
      for (int i = 0; i < 4; ++i) row += wx[i] * texelFetch(MEDIA_GLSL_LUT, ivec3(fx + i, fz + j, layer), 0);
      sum += wz[j] * row;
    }
    return sum;
  }
  if ((medium.lut_layout.w & MEDIA_GPU_LUT_MANUAL_BILINEAR) != 0) {
    float fs = clamp(x * (nx - 1.0), 0.0, nx - 1.0);
    float ft = clamp(z * (nz - 1.0), 0.0, nz - 1.0);
    int i0 = min(int(fs), int(nx) - 2), j0 = min(int(ft), int(nz) - 2);
    float a = fs - float(i0), b = ft - float(j0);
    vec4 v00 = texelFetch(MEDIA_GLSL_LUT, ivec3(i0, j0, layer), 0);
    vec4 v10 = texelFetch(MEDIA_GLSL_LUT, ivec3(i0 + 1, j0, layer), 0);
    vec4 v01 = texelFetch(MEDIA_GLSL_LUT, ivec3(i0, j0 + 1, layer), 0);
    vec4 v11 = texelFetch(MEDIA_GLSL_LUT, ivec3(i0 + 1, j0 + 1, layer), 0);
    return (1.0 - b) * ((1.0 - a) * v00 + a * v10) + b * ((1.0 - a) * v01 + a * v11);
  }
  return textureLod(MEDIA_GLSL_LUT, vec3(lut_uv_from_unit(x, nx), lut_uv_from_unit(z, nz), float(layer)), 0.0);
}

// Σ_i σ_s,i,c R_i(x, z) of table layer L (0: w = 1, 1: sin ξ, 2: cos ξ) for colour channel c,
// and Σ_i σ_s,i,c |R_i| in `magnitude` (the fixed spot falloff's conditioning check).
float medium_lut_weighted(int L, float x, float z, int c, out float magnitude) {
  int nt = medium.lut_layout.x, per = medium.lut_layout.z;
  float sum = 0.0;
  magnitude = 0.0;
  for (int a = 0; a < per; ++a) {
    vec4 r = medium_lut_fetch(L * per + a, x, z);
    for (int k = 0; k < 4; ++k) {
      int i = 4 * a + k;
      if (i < nt) {
        sum += medium.term_sigma_s[i][c] * r[k];
        magnitude += medium.term_sigma_s[i][c] * abs(r[k]);
      }
    }
  }
  return sum;
}

// The lookup hook of kernels/point_inscatter.h's point_segment_channel: Σ_i σ_s,i,c R_i(x, z) of
// layer 0.
float media_point_lut_weighted(int channel, float x, float z) {
  float magnitude;
  return medium_lut_weighted(0, x, z, channel, magnitude);
}
#endif

#endif  // MEDIA_GLSL_MEDIUM_TABLE
