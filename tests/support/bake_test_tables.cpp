// SPDX-License-Identifier: Apache-2.0
// The ctest fixture `test_tables` (tests/test_tables.h): bakes every shared default-size table
// into DIR, so the tests that need them load instead of each building its own.
//
//   bake_test_tables [--reuse] DIR
//
// Without --reuse every table is baked afresh (a table from an earlier build of the LUT code must
// never stand in for this one's).  --reuse keeps the files already in DIR that hold the right
// medium and options: the sanitizer tree uses it on the tables the plain tree baked from the same
// sources minutes earlier in `make test`.  Writes are atomic (save_lut: temporary + rename), so
// an interrupted bake leaves no partial table.  Exit status 0 when every table is in place.
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "test_tables.h"

int main(int argc, char** argv) {
  bool reuse = false;
  std::string dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help") {
      std::printf("usage: bake_test_tables [--reuse] DIR\n");
      return 0;
    }
    if (a == "--reuse") {
      reuse = true;
    } else if (dir.empty() && !a.empty() && a[0] != '-') {
      dir = a;
    } else {
      std::fprintf(stderr, "bake_test_tables: unexpected argument '%s' (usage: bake_test_tables [--reuse] DIR)\n",
                   a.c_str());
      return 2;
    }
  }
  if (dir.empty()) {
    std::fprintf(stderr, "bake_test_tables: missing DIR (usage: bake_test_tables [--reuse] DIR)\n");
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "bake_test_tables: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return 1;
  }
  int failures = 0;
  for (const media::test::TableSpec& s : media::test::table_specs()) {
    const std::string path = media::test::table_path(dir, s);
    if (reuse) {
      media::Result<media::LoadedLut> have = media::load_lut(path);
      if (have.ok() && media::test::table_matches(have.value().lut, s)) {
        std::printf("%s: reused\n", path.c_str());
        continue;
      }
    }
    const media::MediumLut lut = media::MediumLut::build(s.medium, s.options);
    const media::Result<void> w = media::save_lut(lut, path, media::LutFileInfo{});
    if (!w.ok()) {
      std::fprintf(stderr, "bake_test_tables: %s\n", w.error().message.c_str());
      ++failures;
      continue;
    }
    std::printf("%s: baked (%d x %d, %d layer(s), %zu term(s))\n", path.c_str(), lut.nx(), lut.nz(), lut.layers(),
                lut.medium().terms().size());
  }
  return failures == 0 ? 0 : 1;
}
