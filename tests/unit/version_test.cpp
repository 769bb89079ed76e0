// SPDX-License-Identifier: Apache-2.0
// media/version.h against the CMake project version it is generated from (the build passes
// project(polyvol VERSION …) as POLYVOL_PROJECT_VERSION) and against CITATION.cff's version.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "media/version.h"

#ifndef POLYVOL_PROJECT_VERSION
#error "the build passes POLYVOL_PROJECT_VERSION (tests/CMakeLists.txt)"
#endif

namespace {

TEST(Version, MacrosAreTheProjectVersion) {
  EXPECT_STREQ(POLYVOL_VERSION_STRING, POLYVOL_PROJECT_VERSION);
  const std::string parts = std::to_string(POLYVOL_VERSION_MAJOR) + "." +
                            std::to_string(POLYVOL_VERSION_MINOR) + "." +
                            std::to_string(POLYVOL_VERSION_PATCH);
  EXPECT_EQ(parts, POLYVOL_PROJECT_VERSION);
}

TEST(Version, OrderedInteger) {
  static_assert(POLYVOL_VERSION == POLYVOL_MAKE_VERSION(POLYVOL_VERSION_MAJOR, POLYVOL_VERSION_MINOR,
                                                        POLYVOL_VERSION_PATCH));
  static_assert(POLYVOL_MAKE_VERSION(0, 10, 0) > POLYVOL_MAKE_VERSION(0, 9, 99));
  static_assert(POLYVOL_MAKE_VERSION(1, 0, 0) > POLYVOL_MAKE_VERSION(0, 99, 99));
  EXPECT_GE(POLYVOL_VERSION, POLYVOL_MAKE_VERSION(0, 1, 0));
}

// The citation metadata names the same version (a release bumps both).
TEST(Version, CitationFileNamesTheProjectVersion) {
  std::ifstream in(POLYVOL_CITATION_FILE);
  ASSERT_TRUE(in) << POLYVOL_CITATION_FILE;
  const std::regex line(R"re(^version:\s*"?([^"\s]+)"?\s*$)re");
  std::string s, found;
  std::smatch m;
  while (std::getline(in, s)) {
    if (std::regex_match(s, m, line)) found = m[1];
  }
  EXPECT_EQ(found, POLYVOL_PROJECT_VERSION);
}

}  // namespace
