// SPDX-License-Identifier: Apache-2.0
// What the LUT file tests (tests/unit/lut_file_test.cpp) and the polyvol-bake CLI tests
// (tests/tools/bake_cli_test.cpp) share: a small two-term medium (its tables: test_tables.h
// small_lut), and a fixture that gives each test a fresh scratch folder.
#ifndef POLYVOL_TESTS_LUT_FILE_FIXTURE_H
#define POLYVOL_TESTS_LUT_FILE_FIXTURE_H

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>
#include <system_error>

#include "media/medium.h"
#include "media/tables/medium_lut.h"
#include "test_tables.h"  // small_lut

namespace media::test {

namespace fs = std::filesystem;

inline Medium two_term_medium() {
  return Medium({{PhaseFunction::henyey_greenstein(0.63), Rgb(0.011, 0.013, 0.017)},
                 {PhaseFunction::rayleigh(), Rgb(0.002, 0.004, 0.009)}},
                Rgb(0.0011, 0.0, 0.0041), PhaseMode::physical, "two-term");
}

// The names in dir (not recursive).
inline std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A fresh scratch folder per test (dir_, path(name)), made writable again and removed after it.
class LutFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("polyvol_lut_test_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

}  // namespace media::test

#endif  // POLYVOL_TESTS_LUT_FILE_FIXTURE_H
