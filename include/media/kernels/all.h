// SPDX-License-Identifier: Apache-2.0
// Every polyvol kernel, in dependency order.  Valid C++ and GLSL (include prelude.h semantics).
#ifndef MEDIA_KERNELS_ALL_H
#define MEDIA_KERNELS_ALL_H
#include "prelude.h"
#include "phase.h"
#include "phase_sampling.h"
#include "transmittance.h"
#include "point_light.h"
#include "point_inscatter.h"
#include "cone.h"
#include "spot_falloff.h"
#include "spot_inscatter.h"
#include "attenuation.h"
#endif
