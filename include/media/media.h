// SPDX-License-Identifier: Apache-2.0
// Umbrella header: the header-only polyvol core, polyvol::media (no Vulkan, Ceres or I/O-library
// includes; the medium JSON reader, media/io/medium_json.h, is polyvol::io's).  Its include closure
// is checked by scripts/check-structure.py.
#ifndef MEDIA_MEDIA_H
#define MEDIA_MEDIA_H
#include "artist.h"
#include "color.h"
#include "errors.h"
#include "inscatter.h"
#include "kernels/all.h"
#include "medium.h"
#include "phase.h"
#include "phase_sampler.h"
#include "presets.h"
#include "quadrature.h"
#include "tabulated_phase.h"
#endif
