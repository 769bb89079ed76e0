// SPDX-License-Identifier: Apache-2.0
// polyvol._polyvol.render: one frame of polyvol-render from Python (polyvol/_render.py wraps and
// documents it).  The scene, light, camera and sun choices are polyvol-render's own
// (src/render/gltf_scene.h choose_scene), the frame is SceneRenderer's with the "full" quality
// preset (the CLI's default), the reference is src/render/reference.h's.
//
// method "vulkan":    the no-scatter image, the volume layer's in-scatter and composite.
// method "reference": the same GPU frame's no-scatter image, shadow maps and scene depth, with the
//                     in-scatter integrated on the CPU (render_reference) and composited as the
//                     GPU does (apply_lighting): final = L_in + C_scene · e^{−σ_t s}.
// Both return the eye–surface distance s per pixel (the s of the transmittance).
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <variant>

#include "bench.h"
#include "common.h"
#include "gltf_scene.h"
#include "headless.h"
#include "interrupt.h"
#include "media/lut_defaults.h"
#include "media/io/medium_json.h"
#include "media/tables/medium_lut.h"
#include "media/presets.h"
#include "reference.h"
#include "scene_renderer.h"

namespace pv {

namespace {

namespace mr = media::render;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Request {
  std::string scene, light, camera, sun, method, medium_name;
  std::shared_ptr<media::Medium> medium;  // null: medium_name (a preset or a JSON file)
  std::shared_ptr<media::MediumLut> lut;  // given: its medium is the medium, no bake
  bool light_given = false;
  py::object progress;  // None, or progress(stage, fraction), called on the worker thread
  int width = 0, height = 0, lut_nx = 0, lut_nz = 0, threads = 0;
};

struct Output {
  mr::ImageRgb noscatter, inscatter, final_image;
  std::vector<float> distance;  // per pixel, row 0 = top
  std::string scene, light, medium, device;
  std::vector<std::string> notes;
  std::vector<mr::PassTime> gpu_ms;
  double lut_bake_s = 0.0, frame_s = 0.0, reference_s = 0.0, total_s = 0.0;
};

// polyvol-render's --medium: a preset name or a medium JSON file (the CLIs' resolver).
media::Medium medium_named(const std::string& name) {
  auto r = media::medium_by_name_or_file(name);
  if (!r) throw std::invalid_argument("medium: " + r.error().message);
  return r.value();
}

// The eye–surface distance of every pixel from the read-back depth (reference.h pixel_ray).
std::vector<float> pixel_distances(const mr::ReferenceView& view) {
  std::vector<float> d(std::size_t(view.width) * std::size_t(view.height));
  mr::for_each_pixel_ray(view, [&](int x, int y, const glm::dvec3&, double len) {
    d[std::size_t(y) * std::size_t(view.width) + std::size_t(x)] = float(len);
  });
  return d;
}

// apply_lighting's composite on the CPU: L_in + C_scene · e^{−σ_t s}.
mr::ImageRgb composite(const mr::ImageRgb& inscatter, const mr::ImageRgb& scene, const std::vector<float>& distance,
                       const media::Rgb& sigma_t) {
  mr::ImageRgb out(scene.width, scene.height);
  for (std::size_t p = 0; p < distance.size(); ++p) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double t = std::exp(-sigma_t[int(c)] * double(distance[p]));
      out.rgb[3 * p + c] = float(double(inscatter.rgb[3 * p + c]) + double(scene.rgb[3 * p + c]) * t);
    }
  }
  return out;
}

// Calls the Python progress(stage, fraction) with the GIL.  An exception it raises is kept in
// `error` and cancels the work through `cancel` (render_reference must not be unwound from its
// callback: its pool threads are still running); the caller rethrows it.
struct Progress {
  const py::object* fn;
  media::Cancel& cancel;
  std::exception_ptr error;
  void operator()(const char* stage, double fraction) {
    if (fn->is_none() || error) return;
    py::gil_scoped_acquire gil;
    try {
      (*fn)(stage, fraction);
    } catch (...) {
      error = std::current_exception();
      cancel.request();
    }
  }
};

// The whole call on the worker thread: a media::Error (raised as its Python exception by the
// caller), or the images.  Scene and argument errors throw std::invalid_argument (ValueError).
std::variant<Output, media::Error> render_stages(const Request& q, const media::Cancel& cancel, Progress& progress) {
  const auto t0 = Clock::now();
  mr::gltf::SceneOptions so;
  so.camera = q.camera;
  so.sun = q.sun;
  so.light_given = q.light_given;
  so.medium_given = q.medium != nullptr || !q.medium_name.empty() || q.lut != nullptr;
  const std::string light = q.light_given ? q.light : std::string("spot");  // the CLI's default
  mr::gltf::SceneChoice choice = mr::gltf::choose_scene(q.scene, light, q.medium_name.empty() ? "fog" : q.medium_name, so);
  const auto kind = mr::light_kind_from_string(choice.light);
  if (!kind) throw std::invalid_argument("unknown light '" + q.light + "' (one of: directional, spot, omni)");
  const media::Medium medium = q.lut ? q.lut->medium() : q.medium ? *q.medium : medium_named(choice.medium);
  if (q.lut && (q.medium || !q.medium_name.empty())) {
    const media::Medium given = q.medium ? *q.medium : medium_named(q.medium_name);
    if (media::to_json(given) != media::to_json(medium)) {
      throw std::invalid_argument("lut: the table is of another medium than medium= (give one of them)");
    }
  }
  cancel.check();

  Output out;
  out.scene = choice.scene.name;
  out.light = choice.light;
  const bool object_given = q.medium || q.lut;  // then choice.medium is only the CLI's default
  out.medium = !medium.name().empty() ? medium.name() : object_given ? std::string("(unnamed medium)") : choice.medium;
  out.notes = choice.notes;
  // The device first: a machine without one fails before the table bake.
  media::vk::HeadlessOptions ho;
  ho.validation = false;
  auto dev_r = media::vk::HeadlessDevice::create(ho);
  if (!dev_r) {
    media::Error e = dev_r.error();
    e.message = "polyvol.render needs a Vulkan 1.3 device (method \"" + q.method +
                "\" too: the reference integrates the GPU's shadow maps and depth), and none is usable: " + e.message;
    return e;
  }
  auto dev = std::move(dev_r).value();
  out.device = dev->device_name();
  std::optional<media::MediumLut> baked;
  const media::MediumLut* lut = q.lut.get();
  if (!lut && !medium.terms().empty()) {  // a medium that scatters nothing needs no table
    media::LutOptions lo;
    lo.nx = q.lut_nx;
    lo.nz = q.lut_nz;
    lo.threads = q.threads;
    lo.cancel = &cancel;
    lo.progress = [&](double f) { progress("table", f); };
    const auto t = Clock::now();
    baked = media::MediumLut::build(medium, lo);
    lut = &*baked;
    out.lut_bake_s = seconds_since(t);
  }
  const mr::bench::QualityPreset preset = *mr::bench::preset_by_name("full");
  const VkExtent2D extent{uint32_t(q.width), uint32_t(q.height)};
  auto renderer_r = lut ? mr::SceneRenderer::create(*dev, *lut, extent, 64, preset.quality)
                        : mr::SceneRenderer::create(*dev, medium, extent, 64, preset.quality);
  if (!renderer_r) return renderer_r.error();
  mr::RenderSettings rs;
  rs.width = q.width;
  rs.height = q.height;
  rs.light = *kind;
  mr::bench::apply(preset, rs);
  cancel.check();
  progress("frame", 0.0);
  const auto t_frame = Clock::now();
  auto frame_r = renderer_r.value()->render(choice.scene, rs);
  if (!frame_r) return frame_r.error();
  mr::FrameResult frame = std::move(frame_r).value();
  out.frame_s = seconds_since(t_frame);
  progress("frame", 1.0);
  cancel.check();
  out.gpu_ms = frame.gpu_ms;
  out.distance = pixel_distances(frame.view);
  out.noscatter = std::move(frame.noscatter);
  if (q.method == "reference") {
    mr::ReferenceStats stats;
    out.inscatter = mr::render_reference(medium, frame.light, frame.shadows, frame.view, q.threads, &stats, HUGE_VAL,
                                         [&](double f) { progress("reference", f); }, &cancel);
    out.reference_s = stats.seconds;
    out.final_image = composite(out.inscatter, out.noscatter, out.distance, medium.sigma_t());
  } else {
    out.inscatter = std::move(frame.inscatter);
    out.final_image = std::move(frame.final_image);
  }
  out.total_s = seconds_since(t0);
  return out;
}

std::variant<Output, media::Error> render_request(const Request& q, const media::Cancel& cancel) {
  media::Cancel local(&cancel);  // also requested by a progress callback that raised
  Progress progress{&q.progress, local, nullptr};
  try {
    auto r = render_stages(q, local, progress);
    if (progress.error) std::rethrow_exception(progress.error);
    return r;
  } catch (const media::Cancelled&) {
    if (progress.error) std::rethrow_exception(progress.error);
    throw;
  }
}

py::array_t<float> image_array(const mr::ImageRgb& img) {
  py::array_t<float> a({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(3)});
  std::memcpy(a.mutable_data(), img.rgb.data(), img.rgb.size() * sizeof(float));
  return a;
}

py::dict result_dict(const Output& o, int width, int height) {
  py::array_t<float> depth({py::ssize_t(height), py::ssize_t(width)});
  std::memcpy(depth.mutable_data(), o.distance.data(), o.distance.size() * sizeof(float));
  py::dict gpu;
  for (const mr::PassTime& p : o.gpu_ms) gpu[py::str(p.pass)] = p.ms;
  py::dict seconds;
  seconds["lut_bake"] = o.lut_bake_s;
  seconds["frame"] = o.frame_s;
  seconds["reference"] = o.reference_s;
  seconds["total"] = o.total_s;
  py::dict d;
  d["noscatter"] = image_array(o.noscatter);
  d["inscatter"] = image_array(o.inscatter);
  d["final"] = image_array(o.final_image);
  d["depth"] = depth;
  d["seconds"] = seconds;
  d["gpu_ms"] = gpu;
  d["scene"] = o.scene;
  d["light"] = o.light;
  d["medium"] = o.medium;
  d["device"] = o.device;
  d["notes"] = o.notes;
  return d;
}

void check_size(int v, const char* field) {
  if (v < 1 || v > 8192) media::fail(field, double(v), "must be in 1..8192");
}

}  // namespace

void bind_render(py::module_& m) {
  m.def(
      "render",
      [](const std::string& scene, const py::object& medium, const std::optional<std::string>& light,
         const std::string& camera, const std::string& sun, int width, int height, const std::string& method,
         int lut_nx, int lut_nz, int threads, std::shared_ptr<media::MediumLut> lut, py::object progress) {
        Request q;
        q.scene = scene;
        q.light = light.value_or("");
        q.light_given = light.has_value();
        q.camera = camera;
        q.sun = sun;
        q.method = method;
        if (method != "vulkan" && method != "reference") media::fail("method", method, "must be \"vulkan\" or \"reference\"");
        check_size(width, "size");
        check_size(height, "size");
        if (lut_nx < 8 || lut_nx > 8192 || lut_nz < 8 || lut_nz > 8192) {
          media::fail("lut_size", std::to_string(lut_nx) + "x" + std::to_string(lut_nz), "each must be in 8..8192");
        }
        if (threads < 0) media::fail("threads", double(threads), "must be >= 0 (0: all)");
        q.width = width;
        q.height = height;
        q.lut_nx = lut_nx;
        q.lut_nz = lut_nz;
        q.threads = threads;
        q.lut = std::move(lut);
        if (!progress.is_none() && !PyCallable_Check(progress.ptr())) throw py::type_error("progress: expected a callable or None");
        q.progress = std::move(progress);
        if (py::isinstance<media::Medium>(medium)) {
          q.medium = medium.cast<std::shared_ptr<media::Medium>>();
        } else if (py::isinstance<py::str>(medium)) {
          q.medium_name = medium.cast<std::string>();
          if (q.medium_name.empty()) media::fail("medium", q.medium_name, "must name a preset or a medium .json file");
        } else if (!medium.is_none()) {
          throw py::type_error("medium: expected a polyvol.Medium, a preset name or a medium .json path, not " +
                               std::string(py::str(py::type::of(medium).attr("__name__"))));
        }
        auto r = interruptible([&](const media::Cancel& cancel) { return render_request(q, cancel); });
        if (auto* e = std::get_if<media::Error>(&r)) raise_error(*e);
        return result_dict(std::get<Output>(r), width, height);
      },
      py::arg("scene"), py::arg("medium"), py::arg("light"), py::arg("camera"), py::arg("sun"), py::arg("width"),
      py::arg("height"), py::arg("method"), py::arg("lut_nx") = media::lut_default_nx,
      py::arg("lut_nz") = media::lut_default_nz, py::arg("threads") = 0, py::arg("lut") = py::none(),
      py::arg("progress") = py::none(),
      "One polyvol-render frame as float32 arrays (polyvol.render documents it).");
}

}  // namespace pv
