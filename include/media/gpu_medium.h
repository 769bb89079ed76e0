// SPDX-License-Identifier: Apache-2.0
// Medium → GpuMedium (media/gpu_structs.h): the one converter of a medium to its GPU form.
//
// A pure function (no device): the renderer's uploads (VolumetricContext::create_medium) and the
// compute helpers (vk::make_gpu_medium) both call it, so the same medium and table always give
// the same GpuMedium.  Phase terms are encoded by their phase_types.h rows (gpu_phase_encoding).
#ifndef MEDIA_GPU_MEDIUM_H
#define MEDIA_GPU_MEDIUM_H

#include <optional>
#include <string>
#include <string_view>

#include "errors.h"
#include "gpu_structs.h"
#include "lut_defaults.h"  // LutFilter
#include "medium.h"
#include "phase_types.h"

namespace media {

// The constants of a medium-only table a GpuMedium carries (lut_shape, lut_layout.y).  The
// defaults are the neutral shape of a medium uploaded without a table (a vacuum, an absorber).
struct GpuTableShape {
  double peak_width = 1.0;       // w
  double back_peak_width = 1.0;  // w_b
  int nx = 1, nz = 1;            // texels
  int layers = 1;                // table layers (1 or 3)
  bool catmull_rom = false;      // the table is read through the Catmull–Rom filter (MediumLut::filter())
};

// The shape of a MediumLut (media/tables/medium_lut.h), or of anything with its accessors.
template <class Lut>
GpuTableShape gpu_table_shape(const Lut& lut) {
  return {lut.peak_width(), lut.back_peak_width(), lut.nx(), lut.nz(), lut.layers(),
          lut.filter() == LutFilter::catmull_rom};
}

// The GpuMedium of `m`: σ_t, the terms' σ_s and GPU phase encodings, and the table layout of
// `table` (none: lut_shape 0 and 0 table layers, for kernels that read no table).  `flags` is
// lut_layout.w (MEDIA_GPU_LUT_*).  ErrorCode::unsupported, naming `field` + ".terms", for more
// than MEDIA_GPU_MAX_TERMS terms or a term whose type has no GPU form (tabulated).
inline Result<gpu::GpuMedium> gpu_medium_from(const Medium& m, const std::optional<GpuTableShape>& table, int flags,
                                              std::string_view field = "medium") {
  const std::string f(field);
  const int nt = int(m.terms().size());
  if (nt > MEDIA_GPU_MAX_TERMS) {
    return Error{ErrorCode::unsupported, f + ".terms: " + std::to_string(nt) + " terms (at most " +
                                             std::to_string(MEDIA_GPU_MAX_TERMS) + " on the GPU)"};
  }
  gpu::GpuMedium g{};
  const Rgb st = m.sigma_t();
  g.sigma_t = glm::vec4(float(st.r), float(st.g), float(st.b), 0.0f);
  for (int i = 0; i < nt; ++i) {
    const PhaseTerm& t = m.terms()[std::size_t(i)];
    const std::optional<GpuPhaseEncoding> e = gpu_phase_encoding(t.phase, m.mode());
    if (!e) {
      return Error{ErrorCode::unsupported, f + ".terms[" + std::to_string(i) + "].phase: " +
                                               std::string(to_string(t.phase.type)) + " has no GPU form"};
    }
    g.term_sigma_s[i] = glm::vec4(float(t.sigma_s.r), float(t.sigma_s.g), float(t.sigma_s.b), float(e->id));
    g.term_params[i] = glm::vec4(e->params[0], e->params[1], e->params[2], e->params[3]);
  }
  g.lut_layout = glm::ivec4(nt, 0, (nt + 3) / 4, flags);
  if (table) {
    g.lut_shape = glm::vec4(float(table->peak_width), float(table->back_peak_width), float(table->nx), float(table->nz));
    g.lut_layout.y = table->layers;
    if (table->catmull_rom) g.lut_layout.w |= MEDIA_GPU_LUT_CATMULL_ROM;
  }
  return g;
}

}  // namespace media

#endif  // MEDIA_GPU_MEDIUM_H
