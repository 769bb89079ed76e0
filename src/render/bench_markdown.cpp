// SPDX-License-Identifier: Apache-2.0
// polyvol-render --bench: the Markdown tables of a run_bench result (bench.h).
#include <cstdint>
#include <sstream>
#include <string>

#include "bench_parts.h"

namespace media::render::bench {

using detail::fmt;
using detail::jd;
using nlohmann::json;

std::string markdown(const json& r) {
  std::ostringstream m;
  const bool cpu = r.value("device_type", "") == "cpu";
  m << "Device: " << r.value("device", std::string("?")) << (cpu ? " (CPU device: times are CPU emulation)" : "")
    << "; size " << r["size"][0].get<int>() << "×" << r["size"][1].get<int>() << "; light "
    << r.value("light", std::string("?")) << ".\n\n";
  if (r.contains("table")) {
    m << "### Per preset and scene: pass times and error against the CPU reference\n\n"
      << "| preset | scene | shadow maps (ms) | scene (ms) | volume (ms) | volume wall (ms) | apply lighting (ms) | "
         "PSNR (dB) | rel. RMSE | reference (s) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& t : r["table"]) {
      const json& g = t["gpu_ms"].empty() ? t["wall_ms"] : t["gpu_ms"];
      m << "| " << t["preset"].get<std::string>() << " | " << t["scene"].get<std::string>() << " | "
        << fmt("%.2f", jd(g.value("shadow_maps", json()))) << " | " << fmt("%.2f", jd(g.value("scene", json())))
        << " | " << fmt("%.1f", jd(t["volume_ms"])) << " | " << fmt("%.1f", jd(t["volume_wall_ms"])) << " | "
        << fmt("%.2f", jd(g.value("apply_lighting", json()))) << " | " << fmt("%.1f", jd(t["psnr_db"])) << " | "
        << fmt("%.2e", jd(t["relative_rmse"])) << " | " << fmt("%.1f", jd(t["reference_s"])) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("equal_error")) {
    m << "### Polygonal volumes vs the ray-marching baseline at equal error\n\n"
      << "N* = the baseline's sample count whose relative RMSE equals the volume's (sweep ×2 from "
         "the smallest N, bisection in log N, log-log interpolation; *extrapolated* = beyond the largest N "
         "swept: error along the last log-log slope, time linear in N).\n\n"
      << "| preset | scene | volume rel. RMSE | N* | ray march at N* (ms) | volume (ms) | volume speed-up | how |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (const json& e : r["equal_error"]) {
      m << "| " << e["preset"].get<std::string>() << " | " << e["scene"].get<std::string>() << " | "
        << fmt("%.2e", jd(e["target_rmse"])) << " | " << fmt("%.0f", jd(e["n_star"])) << " | "
        << fmt("%.1f", jd(e["raymarch_ms_at_n_star"])) << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | "
        << fmt("%.2f×", jd(e["speedup"])) << " | "
        << (e["extrapolated"].get<bool>() ? "extrapolated" : (e["bracketed"].get<bool>() ? "bracketed" : "?"))
        << " (N " << e["bracket"][0]["n"].get<int>() << "–" << e["bracket"][1]["n"].get<int>() << ") |\n";
    }
    m << "\n";
  }
  if (r.contains("emitters")) {
    m << "### Emitter scaling: one spotlight vs k² narrow ones tiling its cone\n\n"
      << "*solid angle*: Σ of the narrow cones' solid angles over the big one's (circles around the cells of a "
         "square grid around the big circle; *tangent cones*: circles inside the cells, which touch without "
         "overlapping); *screen coverage*: Σ of the pixels each light lights (its own "
         "reference) over the big light's — from the side a ray crosses several narrow volumes; along the axis "
         "each ray stays in about one.\n\n"
      << "| view | lights | shadow map per light | solid angle | screen coverage | volume (ms) | ratio to 1 light "
         "| ratio / screen coverage | shadow maps (ms) | PSNR (dB) | rel. RMSE |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& e : r["emitters"]) {
      m << "| " << e.value("view", std::string("scene camera")) << " | " << e["lights"].get<int>() << " | "
        << e["shadow_size"].get<int>() << "²" << (e["split_shadow"].get<bool>() ? " (split)" : "")
        << (e.value("tangent_cones", false) ? ", tangent cones" : "") << " | "
        << fmt("%.2f", jd(e["coverage_ratio"])) << " | " << fmt("%.2f", jd(e.value("screen_coverage_ratio", json())))
        << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | " << fmt("%.2f×", jd(e["ratio_to_single"])) << " | "
        << fmt("%.2f×", jd(e.value("ratio_per_coverage", json()))) << " | " << fmt("%.1f", jd(e["shadow_maps_ms"]))
        << " | " << fmt("%.1f", jd(e.value("psnr_db", json()))) << " | "
        << fmt("%.2e", jd(e.value("relative_rmse", json()))) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("cascades")) {
    const json& c = r["cascades"];
    m << "### Cascaded shadow maps (directional light, λ = " << fmt("%.2f", jd(c["lambda"]))
      << "): error against the own reference (same maps) and against a fine reference (one "
      << c["truth_shadow_size"].get<int>() << "² map); *near*: the in-scatter of view depths below "
      << fmt("%.0f", jd(c["near_view_depth"])) << " only, CPU reference of the maps vs the fine one\n\n"
      << "| scene | cascades × map | near texel density | volume (ms) | ratio to 1 map | PSNR own (dB) | rel. RMSE own "
         "| PSNR fine (dB) | rel. RMSE fine | rel. RMSE fine, near | splits (view depth) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& e : c["rows"]) {
      std::string sp;
      for (const json& d : e["splits"]) sp += (sp.empty() ? "" : ", ") + (d.is_null() ? std::string("∞") : fmt("%.1f", jd(d)));
      m << "| " << e["scene"].get<std::string>() << " | " << e["cascades"].get<int>() << " × " << e["shadow_size"].get<int>()
        << "² | " << fmt("%.2f×", jd(e["near_texel_density"])) << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | "
        << fmt("%.2f×", jd(e["ratio_to_one_map"])) << " | " << fmt("%.1f", jd(e["psnr_db"])) << " | "
        << fmt("%.2e", jd(e["relative_rmse"])) << " | " << fmt("%.1f", jd(e["fine_psnr_db"])) << " | "
        << fmt("%.2e", jd(e["fine_relative_rmse"])) << " | " << fmt("%.2e", jd(e["near_fine_relative_rmse"])) << " | "
        << (sp.empty() ? "–" : sp) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("mesh")) {
    m << "### Mesh options on dense occluders: shadow-map pre-filters and coarser meshes vs the exact mesh\n\n"
      << "*own*: against the CPU reference of the same (filtered) map — the accounting; *bias*: against the exact "
         "mesh's reference — what the option costs in accuracy; *crossings*: the reference's lit intervals per "
         "pixel (the volume faces a ray meets).  The CPU reference does not model coarse meshes: for "
         "*mesh ÷ 2* and *adaptive* it is the exact map's, so their own error is their bias.\n\n"
      << "| scene | light | variant | volume (ms) | ratio to exact | triangles | crossings / px | PSNR own (dB) | "
         "bias rel. RMSE |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const json& e : r["mesh"]) {
      m << "| " << e["scene"].get<std::string>() << " | " << e["light"].get<std::string>() << " | "
        << e["variant"].get<std::string>() << " | " << fmt("%.1f", jd(e["volume_ms"])) << " | "
        << fmt("%.2f×", jd(e["ratio_to_exact"])) << " | " << e["mesh_triangles"].get<std::uint64_t>() << " | "
        << fmt("%.2f", jd(e["lit_intervals_per_pixel"])) << " | " << fmt("%.1f", jd(e["psnr_db"])) << " | "
        << fmt("%.2e", jd(e["bias_relative_rmse"])) << " |\n";
    }
    m << "\n";
  }
  if (r.contains("temporal")) {
    const json& t = r["temporal"];
    const json& off = t["off"];
    m << "### Temporal: moving camera and jittered static camera (" << t["scene"].get<std::string>() << ", "
      << t["frames"].get<int>() << " frames)\n\n"
      << "| temporal filter | mean rel. RMSE (moving) | mean PSNR (moving, dB) | flicker: volume | flicker: reference "
         "| flicker: error |\n|---|---|---|---|---|---|\n"
      << "| off | " << fmt("%.2e", jd(off["moving_camera"]["mean_relative_rmse"])) << " | "
      << fmt("%.1f", jd(off["moving_camera"]["mean_psnr_db"])) << " | " << fmt("%.3e", jd(off["flicker"]["volume"]))
      << " | " << fmt("%.3e", jd(off["flicker"]["reference"])) << " | " << fmt("%.3e", jd(off["flicker"]["error"]))
      << " |\n";
    for (const char* key : {"off_same_preset", "on"}) {
      const json& x = t[key];
      if (x.is_null()) {
        m << "| " << key << " | not measured (no temporal preset in the library, or it failed) | | | | |\n";
        continue;
      }
      m << "| " << key << " (" << x["preset"]["name"].get<std::string>() << ") | "
        << fmt("%.2e", jd(x["moving_camera"]["mean_relative_rmse"])) << " | – | "
        << fmt("%.3e", jd(x["flicker"]["volume"])) << " | " << fmt("%.3e", jd(x["flicker"]["reference"])) << " | "
        << fmt("%.3e", jd(x["flicker"]["error"])) << " |\n";
    }
    m << "\nPer-frame relative RMSE (moving, filter off):";
    for (const json& f : off["moving_camera"]["frames"]) m << " " << fmt("%.2e", jd(f["relative_rmse"]));
    m << ".\n\n";
  }
  if (r.contains("baselines")) m << detail::baselines_markdown(r["baselines"]);
  if (r.contains("errors") && !r["errors"].empty()) {
    m << "### Not measured (errors)\n\n";
    for (const json& e : r["errors"]) m << "- " << e["preset"].get<std::string>() << ": " << e["error"].get<std::string>() << "\n";
    m << "\n";
  }
  return m.str();
}

}  // namespace media::render::bench
