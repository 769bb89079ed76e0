// SPDX-License-Identifier: Apache-2.0
// polyvol::mie from an installed polyvol: a water droplet's efficiencies.
#include <media/mie/mie.h>

#include <cstdio>

int main() {
  const media::mie::Efficiencies e =
      media::mie::compute_efficiencies(media::mie::water_refractive_index(0.55), 10.0);
  std::printf("Q_ext %.6g Q_sca %.6g\n", e.q_ext, e.q_sca);
  return (e.q_ext > 1.0 && e.q_ext < 4.0) ? 0 : 1;
}
