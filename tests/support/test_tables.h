// SPDX-License-Identifier: Apache-2.0
// Default-size (media/lut_defaults.h) medium tables shared by the precision tests.
//
// Baking one costs ~50 ms per phase term and layer on one core (media/tables/medium_lut.h: one shared set of
// quadrature nodes per column), ~5× that under ASan + UBSan, and several tests need the same
// ones.  So the tables are baked ONCE per ctest run by `bake_test_tables` (the ctest
// fixture `test_tables`, tests/CMakeLists.txt) into $POLYVOL_TEST_TABLES/<key>.exr with the
// product's own LUT file format (media/lut/lut_file.h: lossless, so a loaded table is bit-identical to
// the baked one), and the tests load them.  The sanitizer tree points POLYVOL_TEST_TABLES at the
// plain tree's directory (scripts/test-sanitizers.sh): its tests then run the lookups, the error
// models and every assertion under the sanitizers on exactly the tables the plain tree checked,
// while table BUILDING runs under the sanitizers in the small-table tests (point_lut_test,
// lut_file_test, domain_sweep_test, hostile_input_test).
//
// test::table(key) without POLYVOL_TEST_TABLES (a test binary run by hand), or when the file is
// missing or does not hold the spec's medium and options, builds the table in-process instead.
#ifndef POLYVOL_TESTS_TEST_TABLES_H
#define POLYVOL_TESTS_TEST_TABLES_H

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "media/lut/lut_file.h"
#include "media/medium.h"
#include "media/io/medium_json.h"
#include "media/phase.h"
#include "media/tables/medium_lut.h"
#include "media/presets.h"

namespace media::test {

// A small table of `m` (nx × nz; spot_layers: the spot/omni layers too) built in-process on two
// threads: the tests that build tables under the sanitizers (header comment above).
inline MediumLut small_lut(const Medium& m, LutPrecision p, bool spot_layers, int nx = 16, int nz = 16) {
  LutOptions o;
  o.nx = nx;
  o.nz = nz;
  o.precision = p;
  o.spot_layers = spot_layers;
  o.threads = 2;
  return MediumLut::build(m, o);
}

struct TableSpec {
  std::string key;  // file name stem, [a-z0-9-]
  Medium medium;
  LutOptions options;  // default size; spot_layers as needed
};

// Every shared table.  Tests refer to them by key; bake_test_tables bakes exactly these.
inline const std::vector<TableSpec>& table_specs() {
  static const std::vector<TableSpec> specs = [] {
    LutOptions point;  // the point layer only
    point.spot_layers = false;
    const LutOptions spot;  // all three layers
    std::vector<TableSpec> s;
    // point_lut_test.cpp, PointLut.ErrorModelAtDefaultSize: forward lobes to g = 0.95, backward
    // to −0.9, Draine α = 250 (fog), absorption.
    s.push_back({"point-hg095", Medium({{PhaseFunction::henyey_greenstein(0.95), Rgb(0.02, 0.03, 0.04)}}, Rgb(0.01)),
                 point});
    s.push_back({"point-hgm09", Medium({{PhaseFunction::henyey_greenstein(-0.9), Rgb(0.05)}}, Rgb(0.0)), point});
    s.push_back({"point-hg-rayleigh",
                 Medium({{PhaseFunction::henyey_greenstein(0.63), Rgb(0.011, 0.013, 0.017)},
                         {PhaseFunction::rayleigh(), Rgb(0.002, 0.004, 0.009)}},
                        Rgb(0.001, 0.0, 0.004)),
                 point});
    s.push_back({"point-fog", presets::fog(250.0, 12.0), point});
    s.push_back({"point-draine-murky",
                 Medium({{PhaseFunction::draine(-0.37, 2.1), Rgb(0.3)}, {PhaseFunction::mie_murky(), Rgb(0.1)}},
                        Rgb(0.2)),
                 point});
    // spot_test.cpp (fixed falloff: three layers; no falloff reads layer 0 of the same table).
    s.push_back({"spot-hg072-rayleigh",
                 Medium({{PhaseFunction::henyey_greenstein(0.72), Rgb(0.011, 0.013, 0.017)},
                         {PhaseFunction::rayleigh(), Rgb(0.002, 0.004, 0.009)}},
                        Rgb(0.001, 0.0, 0.004)),
                 spot});
    // point_lut_test.cpp, PointLut.ErrorModelAtDefaultSize, the extended media: near-delta lobes
    // both ways, a Draine α = 250 lobe, Jendersie–d'Eon fog droplets of 2 and 20 µm.
    s.push_back({"point-hg09999", Medium({{PhaseFunction::henyey_greenstein(0.9999), Rgb(0.05)}}, Rgb(0.0)), point});
    s.push_back({"point-hgm09999", Medium({{PhaseFunction::henyey_greenstein(-0.9999), Rgb(0.05)}}, Rgb(0.0)), point});
    s.push_back({"point-draine250", Medium({{PhaseFunction::draine(0.8, 250.0), Rgb(0.04, 0.05, 0.06)}}, Rgb(0.01)),
                 point});
    s.push_back({"point-jd2", Medium({{PhaseFunction::jendersie_deon(2.0), Rgb(0.05)}}, Rgb(0.0)), point});
    s.push_back({"point-jd20", Medium({{PhaseFunction::jendersie_deon(20.0), Rgb(0.05)}}, Rgb(0.002)), point});
    // domain_sweep_test.cpp, DomainSweep.PointLightDefaultTableWithinStatedBound.
    s.push_back({"point-hg083",
                 Medium({{PhaseFunction::henyey_greenstein(0.83), Rgb(0.02, 0.03, 0.05)}}, Rgb(0.001, 0.002, 0.003)),
                 point});
    return s;
  }();
  return specs;
}

inline const TableSpec& table_spec(const std::string& key) {
  for (const TableSpec& s : table_specs()) {
    if (s.key == key) return s;
  }
  std::fprintf(stderr, "test_tables: no table spec '%s'\n", key.c_str());
  std::abort();
}

inline std::string table_path(const std::string& dir, const TableSpec& s) { return dir + "/" + s.key + ".exr"; }

// Whether a loaded table is the one the spec describes: the same medium (its JSON, which
// round-trips bit-exactly) and the same size, layers and precision.
inline bool table_matches(const MediumLut& lut, const TableSpec& s) {
  return lut.nx() == s.options.nx && lut.nz() == s.options.nz && lut.layers() == (s.options.spot_layers ? 3 : 1) &&
         lut.precision() == s.options.precision && to_json(lut.medium()) == to_json(s.medium);
}

// The table of `key`: loaded from $POLYVOL_TEST_TABLES when it is there and matches, else built.
// Cached for the process (tests hold a reference).
inline const MediumLut& table(const std::string& key) {
  static std::mutex mu;
  static std::map<std::string, std::unique_ptr<MediumLut>> cache;
  const std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  const TableSpec& s = table_spec(key);
  std::unique_ptr<MediumLut> lut;
  const char* dir = std::getenv("POLYVOL_TEST_TABLES");
  if (dir && *dir) {
    Result<LoadedLut> r = load_lut(table_path(dir, s));
    if (r.ok() && table_matches(r.value().lut, s)) {
      lut = std::make_unique<MediumLut>(std::move(r).value().lut);
    } else {
      std::printf("test_tables: %s not usable (%s); building it in-process\n", table_path(dir, s).c_str(),
                  r.ok() ? "medium or options differ" : r.error().message.c_str());
    }
  }
  if (!lut) lut = std::make_unique<MediumLut>(MediumLut::build(s.medium, s.options));
  return *cache.emplace(key, std::move(lut)).first->second;
}

}  // namespace media::test

#endif  // POLYVOL_TESTS_TEST_TABLES_H
