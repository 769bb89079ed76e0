// SPDX-License-Identifier: Apache-2.0
// Harness of the fragments marked <!-- harness: medium -->: code that works on a medium and its
// table.  It is given
//   const media::Medium& fog        the fog preset
//   const media::MediumLut& lut     fog's table (small, 64 × 16: the fragments only read it)
// and is run; a fragment fails by throwing.
#ifndef POLYVOL_TESTS_DOCS_HARNESS_MEDIUM_H
#define POLYVOL_TESTS_DOCS_HARNESS_MEDIUM_H

#include <cstdio>
#include <exception>
#include <initializer_list>

#include <media/media.h>
#include <media/tables/medium_lut.h>

#define POLYVOL_HARNESS_PARAMS [[maybe_unused]] const media::Medium& fog, [[maybe_unused]] const media::MediumLut& lut

struct Snippet {
  const char* where;  // file:line of the block's fence
  void (*run)(const media::Medium&, const media::MediumLut&);
};

inline int polyvol_harness_main(std::initializer_list<Snippet> snippets) {
  const media::Medium fog = media::presets::fog();
  media::LutOptions options;
  options.nx = 64;
  options.nz = 16;
  const media::MediumLut lut = media::MediumLut::build(fog, options);
  for (const Snippet& s : snippets) {
    try {
      s.run(fog, lut);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: FAILED: threw: %s\n", s.where, e.what());
      return 1;
    }
    std::printf("%s: ok\n", s.where);
  }
  return 0;
}

#endif  // POLYVOL_TESTS_DOCS_HARNESS_MEDIUM_H
