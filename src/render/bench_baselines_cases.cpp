// SPDX-License-Identifier: Apache-2.0
// The baselines part's Sponza cases (bench_baselines.h), in polyvol_gltf: the glTF loader is not
// part of polyvol_render_lib.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "bench_baselines.h"
#include "gltf_scene.h"
#include "media/io/medium_json.h"

namespace media::render::bench {

std::vector<BaselineCase> sponza_baseline_cases(const std::string& glb) {
  const std::filesystem::path path(glb);
  auto medium = load_medium((path.parent_path() / "dust.json").string());
  if (!medium) throw std::runtime_error("baselines: Sponza's medium: " + medium.error().message);
  // The Makefile's SPONZA_VIEW: the sun through the open roof, seen from the −X end of the nave.
  gltf::SceneOptions o;
  o.camera = "-10,5,3.3,6,4.4,2.4,70";
  o.sun = "0,-1,0.57";
  gltf::SceneChoice choice = gltf::choose_scene(glb, "", "", o);
  // The gallery spot of docs/render.md: 2 m below the first floor's vault near the gallery's −X
  // end, aimed along +X and down at the gallery floor, 40° outer cone, 40 W/sr.
  gltf::KhrLight k;
  k.type = gltf::KhrLightType::spot;
  k.position = {-8.0, 6.8, 3.0};
  k.direction = glm::normalize(glm::dvec3(1.0, -0.55, -0.05));
  k.intensity = 683.0 * 40.0;
  k.outer_cone = 40.0 * std::numbers::pi / 180.0;
  LightSetup spot = gltf::light_from_khr(k);
  gltf::fit_shadow_range(choice.scene.mesh, spot);
  std::vector<BaselineCase> out(2);
  out[0].light = "sun";
  out[0].light_setup = choice.scene.directional;
  out[0].crop = {0.25, 0.15, 0.55, 0.95};  // the shafts between the arches
  out[1].light = "gallery spot";
  out[1].light_setup = spot;
  out[1].crop = {0.1, 0.1, 0.9, 0.9};
  for (BaselineCase& c : out) {
    c.scene = "sponza";
    c.scene_data = choice.scene;
    c.medium = medium.value();
    c.medium_name = medium.value().name().empty() ? "dust.json" : medium.value().name();
  }
  return out;
}

std::vector<BaselineCase> default_baseline_cases(const Medium& medium, const std::string& medium_name,
                                                 const std::string& scene, const std::string& sponza_glb,
                                                 const std::function<void(const std::string&)>& log) {
  if (!scene.empty()) return builtin_baseline_cases(medium, medium_name, scene);
  std::vector<BaselineCase> out;
  if (std::filesystem::is_regular_file(sponza_glb)) {
    out = sponza_baseline_cases(sponza_glb);
  } else if (log) {
    log("baselines: no " + sponza_glb + " here: Sponza skipped");
  }
  for (BaselineCase& c : builtin_baseline_cases(medium, medium_name)) out.push_back(std::move(c));
  return out;
}

}  // namespace media::render::bench
