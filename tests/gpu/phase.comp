// SPDX-License-Identifier: Apache-2.0
#version 450
// GPU side of tests/gpu_phase_test.cpp: every phase function and sampling kernel of
// include/media/kernels, evaluated in fp32 from the same headers the C++ test evaluates in double.
#extension GL_GOOGLE_include_directive : require
#include "media/kernels/all.h"
#include "media/gpu_structs.h"

layout(local_size_x = 64) in;
struct Input {
  vec4 a;  // x: μ, y: g, z: α (Draine), w: droplet diameter d [µm] (Jendersie–d'Eon)
  vec4 b;  // x: u ∈ [0, 1] (sampling)
  vec4 c;  // Jendersie–d'Eon parameters computed on the host: (g_HG, g_D, α, w_D)
};
layout(std430, binding = 0) readonly buffer In { Input v[]; } inp;
layout(std430, binding = 1) writeonly buffer Out { float v[]; } outp;
layout(push_constant) uniform Push { uint n; } pc;

// Output slots per input (kept in sync with kPhaseSlots in the test).
#define SLOTS 20

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  float mu = inp.v[i].a.x, g = inp.v[i].a.y, alpha = inp.v[i].a.z, d = inp.v[i].a.w, u = inp.v[i].b.x;
  uint o = i * SLOTS;
  outp.v[o + 0] = phase_isotropic(mu);
  outp.v[o + 1] = phase_rayleigh(mu);
  outp.v[o + 2] = phase_hg(mu, g);
  outp.v[o + 3] = phase_cornette_shanks(mu, g);
  outp.v[o + 4] = phase_draine(mu, g, alpha);
  outp.v[o + 5] = phase_mie_hazy(mu);
  outp.v[o + 6] = phase_mie_murky(mu);
  outp.v[o + 7] = phase_jendersie_deon(mu, d);
  outp.v[o + 8] = phase_gameworks_isotropic(mu);
  outp.v[o + 9] = phase_gameworks_rayleigh(mu);
  outp.v[o + 10] = phase_gameworks_hg(mu, g);
  outp.v[o + 11] = phase_gameworks_mie_hazy(mu);
  outp.v[o + 12] = phase_gameworks_mie_murky(mu);
  outp.v[o + 13] = sample_isotropic(u);
  outp.v[o + 14] = sample_rayleigh(u);
  outp.v[o + 15] = sample_hg(u, g);
  outp.v[o + 16] = cdf_hg(mu, g);
  outp.v[o + 17] = sample_mie_hazy(u);
  outp.v[o + 18] = sample_mie_murky(u);
  vec4 jd = inp.v[i].c;
  outp.v[o + 19] = phase_term_evaluate(MEDIA_GPU_PHASE_HG_DRAINE_MIX, jd.x, jd.y, jd.z, jd.w, mu);
}
