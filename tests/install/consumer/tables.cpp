// SPDX-License-Identifier: Apache-2.0
// polyvol::tables from an installed polyvol, with no image library: a small medium table built
// and read (the in-scatter of an isotropic medium is positive and finite).
#include <media/tables/medium_lut.h>
#include <media/presets.h>

#include <cmath>
#include <cstdio>

int main() {
  media::LutOptions o;
  o.nx = 32;
  o.nz = 16;
  o.spot_layers = false;
  const media::MediumLut lut = media::MediumLut::build(media::presets::by_name("fog").value(), o);
  double v[8] = {};  // one value per phase term (at most 8)
  lut.sample(0, 0.5, 0.5, v);
  std::printf("table %d x %d, texel %.6g\n", lut.nx(), lut.nz(), v[0]);
  return std::isfinite(v[0]) && v[0] > 0.0 ? 0 : 1;
}
