// SPDX-License-Identifier: Apache-2.0
// The froxel fog baseline (see froxels.h): three compute pipelines; the grid, the history, the
// integrated boundaries and the per-pixel result in device-local storage buffers (only the
// shaders touch them), the result copied into a host-visible buffer for the read-back, and the
// frame's constants in host-visible uniform buffers.
#include "froxels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "froxel_structs.h"
#include "render_shaders.h"
#include "scene_pipelines.h"

namespace media::render {

namespace {

constexpr int kMaxCells = 4096, kMaxSlices = 1024, kMaxTaps = 64;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

Error bad(const std::string& field, const std::string& value, const std::string& rule) {
  return Error{ErrorCode::invalid_data, "froxels: " + field + " " + value + " " + rule};
}

// Element n ≥ 0 of the base-2 van der Corput sequence from 1/2 (1/2, 1/4, 3/4, 1/8, …).
double van_der_corput(uint32_t n) {
  double v = 0.0, f = 0.5;
  for (uint32_t i = n + 1; i > 0; i >>= 1, f *= 0.5) v += f * double(i & 1u);
  return v;
}

// Binding `binding` of `set` as the whole of a (device-local) storage buffer.
void write_storage(VkDevice d, VkDescriptorSet set, uint32_t binding, VkBuffer buffer) {
  const vk::DescriptorWrite w{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, {buffer, 0, VK_WHOLE_SIZE}, {}};
  vk::write_set(d, set, {&w, 1}, binding);
}

// A device-local storage buffer (also a copy source: the result is copied to the read-back).
Result<void> device_buffer(vk::HeadlessDevice& dev, VkDeviceSize bytes, const char* what, vk::OwnedBuffer& out) {
  out.reset();
  auto b = vk::OwnedBuffer::device_local(dev.physical_device(), dev.device(), bytes,
                                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, what);
  if (!b) return b.error();
  out = std::move(b).value();
  return {};
}

// The camera's clip-w row f (view depth d(x) = f·(x − eye)).
glm::vec3 clip_w_row(const glm::mat4& vp) { return {vp[0][3], vp[1][3], vp[2][3]}; }

}  // namespace

Result<FroxelSettings> parse_froxel_grid(const std::string& text) {
  FroxelSettings s;
  s.enabled = true;
  const std::size_t colon = text.find(':');
  const std::string grid = text.substr(0, colon);
  int used = 0;
  if (std::sscanf(grid.c_str(), "%dx%dx%d%n", &s.x, &s.y, &s.slices, &used) != 3 || used != int(grid.size())) {
    return bad("grid", "'" + text + "'", "must be XxYxN[:exponential|:uniform] (e.g. 160x90x64)");
  }
  if (colon != std::string::npos) {
    const std::string slices = text.substr(colon + 1);
    if (slices != "exponential" && slices != "uniform") {
      return bad("slice distribution", "'" + slices + "'", "must be exponential or uniform");
    }
    s.exponential = slices == "exponential";
  }
  return s;
}

double froxel_grid_bytes(const FroxelSettings& s) {
  const double cols = double(s.x) * double(s.y);
  return cols * double(s.slices) * 16.0 * 2.0 + cols * (double(s.slices) + 1.0) * 32.0;
}

Result<void> validate_froxels(const FroxelSettings& s, double camera_far) {
  for (auto [field, v, lo, hi] : {std::tuple{"x", s.x, 1, kMaxCells}, std::tuple{"y", s.y, 1, kMaxCells},
                                  std::tuple{"slices", s.slices, 2, kMaxSlices}, std::tuple{"taps", s.taps, 1, kMaxTaps}}) {
    if (v < lo || v > hi) {
      return bad(field, std::to_string(v), "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }
  const double far = s.far > 0.0 ? s.far : camera_far;
  if (!(s.near > 0.0 && std::isfinite(s.near))) return bad("near", num(s.near), "must be positive and finite");
  if (!(std::isfinite(s.far) && s.far >= 0.0)) return bad("far", num(s.far), "must be finite and >= 0 (0: the camera's far plane)");
  if (!(far > s.near)) return bad("far", num(far), "must exceed near " + num(s.near));
  if (!(s.blend > 0.0 && s.blend <= 1.0)) return bad("blend", num(s.blend), "must lie in (0, 1]");
  const double mib = froxel_grid_bytes(s) / (1024.0 * 1024.0);
  if (mib > kFroxelMemoryCapMiB) {
    return bad("grid", std::to_string(s.x) + "x" + std::to_string(s.y) + "x" + std::to_string(s.slices),
               "needs " + num(std::ceil(mib)) + " MiB, over the " + num(kFroxelMemoryCapMiB) + " MiB cap");
  }
  return {};
}

struct FroxelPass::State {
  vk::HeadlessDevice* dev = nullptr;
  vk::ComputePipeline inject, integrate, apply;
  vk::Buffer frame_ubo, medium_ubo;  // host-visible: uploaded every frame
  vk::OwnedBuffer cells[2], sums, out;  // device-local: written and read by the passes only
  vk::Buffer readback;                  // host-visible copy of `out` (what read() downloads)
  int cur = 0;                 // cells[cur] is written this frame, cells[1 − cur] is the history
  FroxelSettings grid{};       // the allocated grid (and the distribution of the history)
  double far = 0.0;
  uint32_t width = 0, height = 0;
  uint32_t frames = 0;         // frames in the history (0: none)
  bool temporal = false;
  glm::mat4 view_proj{1.0f};   // this frame's camera: the next frame's reprojection
  glm::vec3 eye{0.0f};
  VkQueryPool qpool = VK_NULL_HANDLE;
  uint32_t ts_bits = 0;
};

FroxelPass::~FroxelPass() {
  if (st_ && st_->qpool != VK_NULL_HANDLE) vkDestroyQueryPool(st_->dev->device(), st_->qpool, nullptr);
}

Result<std::unique_ptr<FroxelPass>> FroxelPass::create(vk::HeadlessDevice& dev) {
  std::unique_ptr<FroxelPass> p(new FroxelPass());
  p->st_ = std::make_unique<State>();
  State& s = *p->st_;
  s.dev = &dev;
  using T = VkDescriptorType;
  const T ub = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
          img = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  auto inj = vk::ComputePipeline::create(dev, froxel_inject_comp_spirv, {ub, img, ub, ub, sb, sb});
  if (!inj) return inj.error();
  s.inject = std::move(inj).value();
  auto itg = vk::ComputePipeline::create(dev, froxel_integrate_comp_spirv, {ub, ub, sb, sb});
  if (!itg) return itg.error();
  s.integrate = std::move(itg).value();
  auto app = vk::ComputePipeline::create(dev, froxel_apply_comp_spirv, {ub, img, sb, sb});
  if (!app) return app.error();
  s.apply = std::move(app).value();
  for (auto [buf, bytes] : {std::pair{&s.frame_ubo, sizeof(gpu::FroxelFrame)}, std::pair{&s.medium_ubo, sizeof(gpu::GpuMedium)}}) {
    auto b = vk::Buffer::create(dev, bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!b) return b.error();
    *buf = std::move(b).value();
  }
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(dev.physical_device(), &n, nullptr);
  std::vector<VkQueueFamilyProperties> qf(n);
  vkGetPhysicalDeviceQueueFamilyProperties(dev.physical_device(), &n, qf.data());
  s.ts_bits = dev.queue_family() < n ? qf[dev.queue_family()].timestampValidBits : 0;
  if (s.ts_bits > 0) {
    VkQueryPoolCreateInfo qi{};
    qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = 2;
    POLYVOL_VK_CHECK(vkCreateQueryPool(dev.device(), &qi, nullptr, &s.qpool));
  }
  return p;
}

Result<void> FroxelPass::prepare(const FroxelSettings& fs, const FroxelInputs& in, bool reset_history) {
  if (Result<void> r = validate_froxels(fs, in.camera_far); !r) return r;
  State& s = *st_;
  vk::HeadlessDevice& dev = *s.dev;
  const double far = fs.far > 0.0 ? fs.far : in.camera_far;
  const bool same_grid = s.cells[0].size > 0 && fs.x == s.grid.x && fs.y == s.grid.y && fs.slices == s.grid.slices;
  const bool same_slices = same_grid && fs.exponential == s.grid.exponential && fs.near == s.grid.near && far == s.far;
  if (!same_slices || reset_history || !fs.temporal || !s.temporal) s.frames = 0;
  if (!same_grid) {
    const VkDeviceSize cells = VkDeviceSize(fs.x) * fs.y * fs.slices;
    for (auto [buf, bytes, what] : {std::tuple{&s.cells[0], cells * 16, "froxel cells"},
                                    std::tuple{&s.cells[1], cells * 16, "froxel history"},
                                    std::tuple{&s.sums, VkDeviceSize(fs.x) * fs.y * (fs.slices + 1) * 32, "froxel sums"}}) {
      if (Result<void> r = device_buffer(dev, bytes, what, *buf); !r) return r;
    }
  }
  const VkDeviceSize out_bytes = VkDeviceSize(in.width) * in.height * 32;
  if (s.out.size < out_bytes) {
    if (Result<void> r = device_buffer(dev, out_bytes, "froxel result", s.out); !r) return r;
    s.readback = vk::Buffer{};
    auto b = vk::Buffer::create(dev, out_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    if (!b) return b.error();
    s.readback = std::move(b).value();
  }
  gpu::FroxelFrame fr{};
  fr.inv_view_proj = glm::inverse(in.view_proj);
  fr.prev_view_proj = s.view_proj;
  fr.eye = glm::vec4(in.eye, 0.0f);
  fr.axis = glm::vec4(clip_w_row(in.view_proj), 0.0f);
  fr.prev_eye = glm::vec4(s.eye, 0.0f);
  fr.prev_axis = glm::vec4(clip_w_row(s.view_proj), 0.0f);
  fr.grid = glm::ivec4(fs.x, fs.y, fs.slices, fs.taps);
  fr.extent = glm::ivec4(int(in.width), int(in.height), s.frames > 0 ? 1 : 0, fs.shadowed ? 1 : 0);
  const double jitter = fs.temporal ? van_der_corput(s.frames) : 0.5;
  fr.slices = glm::vec4(float(fs.near), float(far), fs.exponential ? 1.0f : 0.0f, float(jitter));
  fr.temporal = glm::vec4(float(std::max(fs.blend, 1.0 / double(s.frames + 1))), 0.0f, 0.0f, 0.0f);
  s.grid = fs;
  s.far = far;
  s.temporal = fs.temporal;
  s.width = in.width;
  s.height = in.height;
  s.view_proj = in.view_proj;
  s.eye = in.eye;
  for (Result<void> r : {s.frame_ubo.upload(&fr, sizeof fr), s.medium_ubo.upload(in.medium, sizeof *in.medium)}) {
    if (!r) return r;
  }
  for (Result<void> r : {s.inject.bind(0, *in.light_block), s.inject.bind(2, s.medium_ubo), s.inject.bind(3, s.frame_ubo),
                         s.integrate.bind(0, s.medium_ubo), s.integrate.bind(1, s.frame_ubo), s.apply.bind(0, s.frame_ubo)}) {
    if (!r) return r;
  }
  const VkDevice d = dev.device();
  const VkBuffer now = s.cells[s.cur].buffer, history = s.cells[1 - s.cur].buffer;
  for (auto [set, binding, buffer] : {std::tuple{s.inject.descriptor_set(), 4u, history}, std::tuple{s.inject.descriptor_set(), 5u, now},
                                      std::tuple{s.integrate.descriptor_set(), 2u, now},
                                      std::tuple{s.integrate.descriptor_set(), 3u, s.sums.buffer},
                                      std::tuple{s.apply.descriptor_set(), 2u, s.sums.buffer},
                                      std::tuple{s.apply.descriptor_set(), 3u, s.out.buffer}}) {
    write_storage(d, set, binding, buffer);
  }
  write_sampler(d, s.inject.descriptor_set(), 1, in.sampler, in.shadow_faces);
  write_sampler(d, s.apply.descriptor_set(), 1, in.sampler, in.scene_depth);
  return {};
}

void FroxelPass::record(VkCommandBuffer cb) const {
  const State& s = *st_;
  const FroxelSettings& g = s.grid;
  if (s.qpool != VK_NULL_HANDLE) {
    vkCmdResetQueryPool(cb, s.qpool, 0, 2);
    vkCmdWriteTimestamp2(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, s.qpool, 0);
  }
  auto between = [cb] {
    vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT);
  };
  s.inject.record(cb, uint32_t(g.x + 3) / 4, uint32_t(g.y + 3) / 4, uint32_t(g.slices + 3) / 4);
  between();
  s.integrate.record(cb, uint32_t(g.x + 7) / 8, uint32_t(g.y + 7) / 8, 1);
  between();
  s.apply.record(cb, (s.width + 7) / 8, (s.height + 7) / 8, 1);
  if (s.qpool != VK_NULL_HANDLE) vkCmdWriteTimestamp2(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, s.qpool, 1);
  // The read-back copy (outside the timed span: an engine composites from the device buffer).
  vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  const VkBufferCopy region{0, 0, VkDeviceSize(s.width) * s.height * 32};
  vkCmdCopyBuffer(cb, s.out.buffer, s.readback.handle(), 1, &region);
  vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                     VK_ACCESS_2_HOST_READ_BIT);
}

Result<void> FroxelPass::read(const ImageRgb& noscatter, ImageRgb& inscatter, ImageRgb& composite, double& gpu_ms) {
  State& s = *st_;
  const std::size_t pixels = std::size_t(s.width) * s.height;
  auto o = s.readback.download_vector<float>(pixels * 8);
  if (!o) return o.error();
  const std::vector<float>& v = o.value();
  inscatter = ImageRgb(int(s.width), int(s.height));
  composite = inscatter;
  for (std::size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c) {
      const float l = v[8 * p + c], t = v[8 * p + 4 + c];
      inscatter.rgb[3 * p + c] = l;
      const float scene = noscatter.rgb.size() == pixels * 3 ? noscatter.rgb[3 * p + c] : 0.0f;
      composite.rgb[3 * p + c] = l + scene * t;
    }
  }
  gpu_ms = 0.0;
  if (s.qpool != VK_NULL_HANDLE) {
    std::array<std::uint64_t, 2> ts{};
    if (vkGetQueryPoolResults(s.dev->device(), s.qpool, 0, 2, sizeof ts, ts.data(), sizeof(std::uint64_t),
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) == VK_SUCCESS) {
      const std::uint64_t mask = s.ts_bits >= 64 ? ~0ull : ((1ull << s.ts_bits) - 1);
      gpu_ms = double((ts[1] - ts[0]) & mask) * double(s.dev->properties().limits.timestampPeriod) * 1e-6;
    }
  }
  // The next frame reads this one as its history.
  s.frames = s.temporal ? s.frames + 1 : 0;
  s.cur = 1 - s.cur;
  return {};
}

}  // namespace media::render
