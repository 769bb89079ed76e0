// GLSL helpers over media/gpu_structs.h for shaders that read the medium-only point/spot table:
// the table lookup (hardware or manual bilinear), the σ_s-weighted channel sum, the medium hook
// media_point_sigma_s_phase (kernels/point_inscatter.h) and the point-light in-scatter.
// Include after media/kernels/all.h and media/gpu_structs.h, with these names declared first:
//   GpuMedium medium;           (e.g. a member of a uniform block)
//   sampler2DArray medium_lut;  (the table, packed as in GpuMedium's comment)
//
// Filtering.  Both paths use MediumLut::sample()'s convention: texel centres at (i + 0.5)/n and
// unit x ∈ [0, 1] mapped onto the first..last centre (kernels::lut_uv_from_unit).
//  - hardware: textureLod with a linear, clamp-to-edge sampler.  The filter weights are fixed
//    point with VkPhysicalDeviceLimits::subTexelPrecisionBits fraction bits (Vulkan only
//    guarantees 4; desktop GPUs use 8), so a weight can be off by 2^-(bits+1) and the result by
//    that fraction of the difference between neighbouring texels;
//  - manual (GpuMedium::lut_layout.w & MEDIA_GPU_LUT_MANUAL_BILINEAR): texelFetch of the four
//    texels and fp32 weights computed from x (n − 1) directly, as MediumLut::sample does in double.
#ifndef POLYVOL_TESTS_GPU_MEDIUM_LUT_GLSL
#define POLYVOL_TESTS_GPU_MEDIUM_LUT_GLSL

// Table texels of array layer `layer` at unit coordinates (x, z).
vec4 medium_lut_fetch(int layer, float x, float z) {
  float nx = medium.lut_shape.z, nz = medium.lut_shape.w;
  if ((medium.lut_layout.w & MEDIA_GPU_LUT_MANUAL_BILINEAR) != 0) {
    float fs = clamp(x * (nx - 1.0), 0.0, nx - 1.0);
    float ft = clamp(z * (nz - 1.0), 0.0, nz - 1.0);
    int i0 = min(int(fs), int(nx) - 2), j0 = min(int(ft), int(nz) - 2);
    float a = fs - float(i0), b = ft - float(j0);
    vec4 v00 = texelFetch(medium_lut, ivec3(i0, j0, layer), 0);
    vec4 v10 = texelFetch(medium_lut, ivec3(i0 + 1, j0, layer), 0);
    vec4 v01 = texelFetch(medium_lut, ivec3(i0, j0 + 1, layer), 0);
    vec4 v11 = texelFetch(medium_lut, ivec3(i0 + 1, j0 + 1, layer), 0);
    return (1.0 - b) * ((1.0 - a) * v00 + a * v10) + b * ((1.0 - a) * v01 + a * v11);
  }
  return textureLod(medium_lut, vec3(lut_uv_from_unit(x, nx), lut_uv_from_unit(z, nz), float(layer)), 0.0);
}

// Σ_i σ_s,i,c R_i(x, z) of table layer L (0: w = 1, 1: sin ξ, 2: cos ξ) for colour channel c.
float medium_lut_weighted(int L, float x, float z, int c) {
  int nt = medium.lut_layout.x, per = medium.lut_layout.z;
  float sum = 0.0;
  for (int a = 0; a < per; ++a) {
    vec4 r = medium_lut_fetch(L * per + a, x, z);
    for (int k = 0; k < 4; ++k) {
      int i = 4 * a + k;
      if (i < nt) sum += medium.term_sigma_s[i][c] * r[k];
    }
  }
  return sum;
}

// The medium hook of kernels/point_inscatter.h: Σ_i σ_s,i,c p_i(μ).
float media_point_sigma_s_phase(int channel, float mu) {
  float sum = 0.0;
  for (int i = 0; i < medium.lut_layout.x; ++i) {
    vec4 s = medium.term_sigma_s[i], p = medium.term_params[i];
    sum += s[channel] * phase_term_evaluate(int(s.w), p.x, p.y, p.z, p.w, mu);
  }
  return sum;
}

// The point-light in-scatter over [t_a, t_b] (t_b = ∞ when b_inf), the GLSL twin of the C++
// media::inscatter_point: the same kernels, only the lookups differ (κ limit 2, 8 panels).
vec3 medium_inscatter_point(GpuPointLight light, vec3 o, vec3 v, float t_a, float t_b, bool b_inf) {
  float h, ya, yb, pa, pb, dy;
  point_segment_geometry(o, v, light.position.xyz, light.position.w, t_a, t_b, b_inf, h, ya, yb, pa, pb, dy);
  float w = medium.lut_shape.x, wb = medium.lut_shape.y;
  float xa = point_lut_x_from_y(ya, w, wb);
  float xb = b_inf ? 1.0 : point_lut_x_from_y(yb, w, wb);
  vec3 result = vec3(0.0);
  for (int c = 0; c < 3; ++c) {
    float st = medium.sigma_t[c];
    float u = st * h;
    float ea = transmittance(st, pa);
    float eb = b_inf ? 0.0 : transmittance(st, pb);
    float first = point_endpoint_term(ea, u, ya, w, medium_lut_weighted(0, xa, point_lut_z_from_uy(u, ya, w), c));
    float second = 0.0;
    if (eb > 0.0) second = point_endpoint_term(eb, u, yb, w, medium_lut_weighted(0, xb, point_lut_z_from_uy(u, yb, w), c));
    float l;
    if (!point_combine(first, second, 2.0, l)) {
      l = point_direct_segment(c, u, point_xi_from_y(ya), point_xi_width(ya, yb, dy, b_inf), ea, 8);
    }
    result[c] = light.intensity[c] * l / h;
  }
  return result;
}

#endif
