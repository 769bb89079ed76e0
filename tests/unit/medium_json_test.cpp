// SPDX-License-Identifier: Apache-2.0
// Medium JSON: exact round trips, strict validation with JSON paths, atomic files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "media/io/medium_json.h"
#include "media/presets.h"

namespace media {
namespace {

void expect_field(const std::string& text, const std::string& field) {
  try {
    medium_from_json(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

bool same(const Medium& a, const Medium& b) {
  if (a.terms().size() != b.terms().size() || a.absorption() != b.absorption() || a.mode() != b.mode() ||
      a.name() != b.name()) {
    return false;
  }
  for (std::size_t i = 0; i < a.terms().size(); ++i) {
    const PhaseTerm &x = a.terms()[i], &y = b.terms()[i];
    if (x.sigma_s != y.sigma_s || x.phase.type != y.phase.type || x.phase.g != y.phase.g ||
        x.phase.alpha != y.phase.alpha || x.phase.diameter_um != y.phase.diameter_um) {
      return false;
    }
    if (x.phase.table && (x.phase.table->values() != y.phase.table->values() || x.phase.table->mu() != y.phase.table->mu())) {
      return false;
    }
  }
  return true;
}

TEST(MediumJson, RoundTripIsBitExact) {
  for (const std::string& n : presets::names()) {
    const Medium m = *presets::by_name(n);
    EXPECT_TRUE(same(medium_from_json(to_json(m)), m)) << n;
  }
  auto t = std::make_shared<TabulatedPhase>(std::vector<double>{-1.0, 0.1, 1.0}, std::vector<double>{0.1, 0.3, 2.0});
  const Medium m({{PhaseFunction::tabulated(t), Rgb(0.1, 0.2, 0.3)},
                  {PhaseFunction::draine(0.6, 5.0), Rgb(1.0 / 3.0)},
                  {PhaseFunction::cornette_shanks(-0.123456789012345), Rgb(1e-300)}},
                 Rgb(0.1), PhaseMode::physical, "mixed");
  const Medium back = medium_from_json(to_json(m));
  EXPECT_TRUE(same(back, m));
  const Medium gw({{PhaseFunction::mie_murky(), Rgb(0.1)}}, Rgb(0.0), PhaseMode::gameworks);
  EXPECT_EQ(medium_from_json(to_json(gw)).mode(), PhaseMode::gameworks);
}

TEST(MediumJson, StrictValidation) {
  const std::string ok = R"({"polyvol_medium": 1, "absorption": [0, 0, 0], "terms": []})";
  EXPECT_NO_THROW(medium_from_json(ok));
  expect_field("{", "json");
  expect_field("[]", "medium");
  expect_field(R"({"absorption": [0,0,0], "terms": []})", "medium.polyvol_medium");
  expect_field(R"({"polyvol_medium": 2, "absorption": [0,0,0], "terms": []})", "medium.polyvol_medium");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [], "colour": 1})", "medium.colour");
  expect_field(R"({"polyvol_medium": 1, "terms": []})", "medium.absorption");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0], "terms": []})", "medium.absorption");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,"x",0], "terms": []})", "medium.absorption[1]");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,-1], "terms": []})", "absorption.b");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": {}})", "medium.terms");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "mode": "fast", "terms": []})", "medium.mode");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [{"type": "hg", "sigma_s": [1,1,1]}]})",
               "terms[0].type");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [{"type": "henyey_greenstein", "sigma_s": [1,1,1]}]})",
               "terms[0].g");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [{"type": "henyey_greenstein", "sigma_s": [1,1,1], "g": 1.2}]})",
               "terms[0].g");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [{"type": "rayleigh", "sigma_s": [1,1,1], "g": 0.2}]})",
               "terms[0].g");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [{"type": "draine", "sigma_s": [1,1,1], "g": 0.2}]})",
               "terms[0].alpha");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [{"type": "tabulated", "sigma_s": [1,1,1], "mu": [-1, 1], "value": [1]}]})",
               "terms[0].value.size");
  expect_field(R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [{"type": "mie_hazy", "sigma_s": [1,-1,1]}]})",
               "terms[0].sigma_s.g");
}

TEST(MediumJson, FilesAreAtomic) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("polyvol_json_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "fog.json").string();
  ASSERT_TRUE(save_medium(presets::fog(), path).ok());
  auto back = load_medium(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().name(), "fog");
  // Unwritable destination: an error, and nothing left behind in the directory.
  auto bad = save_medium(presets::fog(), (dir / "missing" / "x.json").string());
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::io_open);
  // Missing and corrupt inputs.
  EXPECT_EQ(load_medium((dir / "absent.json").string()).error().code, ErrorCode::io_open);
  { std::ofstream(dir / "bad.json") << R"({"polyvol_medium": 1, "absorption": [0,0,0], "terms": [)"; }
  auto corrupt = load_medium((dir / "bad.json").string());
  EXPECT_EQ(corrupt.error().code, ErrorCode::invalid_data);
  EXPECT_NE(corrupt.error().message.find("bad.json"), std::string::npos);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 2);  // fog.json and bad.json: no temporaries
  fs::remove_all(dir);
}

// What a user names a medium by (the CLIs' --medium and the bindings' medium=, one resolver): a
// preset by name before any file of that name, else a medium file; a name that is neither fails
// with io_open naming the presets; a file that is no medium keeps its reader's error.
TEST(MediumJson, ByNameOrFile) {
  namespace fs = std::filesystem;
  auto fog = medium_by_name_or_file("fog");
  ASSERT_TRUE(fog.ok()) << fog.error().message;
  EXPECT_EQ(to_json(fog.value()), to_json(*presets::by_name("fog")));
  const fs::path dir = fs::temp_directory_path() / ("polyvol_by_name_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "haze.json").string();
  ASSERT_TRUE(save_medium(presets::haze(), path).ok());
  auto file = medium_by_name_or_file(path);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(to_json(file.value()), to_json(presets::haze()));
  auto unknown = medium_by_name_or_file("no-such-medium");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::io_open);
  EXPECT_EQ(unknown.error().message.rfind("unknown medium 'no-such-medium': not a preset (", 0), 0u)
      << unknown.error().message;
  for (const std::string& n : presets::names()) {
    EXPECT_NE(unknown.error().message.find(n), std::string::npos) << n << ": " << unknown.error().message;
  }
  EXPECT_EQ(unknown.error().message.find('\n'), std::string::npos);
  { std::ofstream(dir / "bad.json") << R"({"polyvol_medium": 1, "terms": [)"; }
  auto corrupt = medium_by_name_or_file((dir / "bad.json").string());
  ASSERT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error().code, ErrorCode::invalid_data);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace media
