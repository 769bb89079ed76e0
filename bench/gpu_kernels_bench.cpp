// SPDX-License-Identifier: Apache-2.0
// Kernel evaluations per second on the Vulkan device (compute dispatches, fp32) next to the CPU
// evaluating the same kernels in one thread (float for HG/directional, the double
// inscatter_point for the table path).  The device is a HeadlessDevice without validation
// (POLYVOL_VK_DEVICE picks it; on machines without a GPU it is lavapipe, i.e. the CPU again,
// through LLVM-compiled SPIR-V on all cores).  GPU times are wall clock around submit + wait of
// one dispatch (manual time), after a warm-up dispatch (lavapipe compiles shaders at first use);
// both sides process the same N items per iteration, so the ratio table is GPU-vs-CPU speed.
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>

#include "bench_ratio.h"
#include "compute.h"
#include "gpu_kernels_bench_shaders.h"
#include "media/vulkan/light.h"
#include "media/kernels/all.h"
#include "media/tables/medium_lut.h"

namespace {

using namespace media;

constexpr uint32_t kN = 1u << 20;       // HG / directional evaluations per iteration
constexpr uint32_t kRays = 1u << 16;    // point-light rays per iteration (3 channels each)

vk::HeadlessDevice* device() {
  static std::unique_ptr<vk::HeadlessDevice> d = [] {
    vk::HeadlessOptions o;
    o.validation = false;
    auto r = vk::HeadlessDevice::create(o);
    if (!r) {
      std::fprintf(stderr, "no Vulkan device: %s\n", r.error().message.c_str());
      return std::unique_ptr<vk::HeadlessDevice>();
    }
    std::printf("device: %s\n", r.value()->device_name().c_str());
    return std::move(r).value();
  }();
  return d.get();
}

const std::vector<glm::vec4>& inputs() {
  static const std::vector<glm::vec4> v = [] {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::vec4> w(kN);
    for (glm::vec4& x : w) x = glm::vec4(2 * u(rng) - 1, 1.8f * u(rng) - 0.9f, 0.001f + 0.1f * u(rng), 100.0f * u(rng));
    return w;
  }();
  return v;
}

void BM_cpu_hg(benchmark::State& state) {
  const auto& in = inputs();
  std::vector<float> out(kN);
  for (auto _ : state) {
    for (uint32_t i = 0; i < kN; ++i) out[i] = kernels::phase_hg(in[i].x, in[i].y);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kN);
}

void BM_cpu_directional(benchmark::State& state) {
  const auto& in = inputs();
  std::vector<float> out(kN);
  for (auto _ : state) {
    for (uint32_t i = 0; i < kN; ++i) {
      out[i] = kernels::inscatter_directional(0.013f * kernels::phase_hg(in[i].x, in[i].y), in[i].z, in[i].w);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kN);
}

void gpu_kernel(benchmark::State& state, uint32_t mode) {
  vk::HeadlessDevice* d = device();
  if (!d) {
    state.SkipWithError("no Vulkan device");
    return;
  }
  auto in = vk::Buffer::create_from(*d, std::span<const glm::vec4>(inputs()));
  auto out = vk::Buffer::create(*d, kN * sizeof(float));
  auto pipe = vk::ComputePipeline::create(
      *d, bench_kernels_comp_spirv, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 8);
  if (!in || !out || !pipe) {
    state.SkipWithError("Vulkan setup failed");
    return;
  }
  vk::ComputePipeline p = std::move(pipe).value();
  (void)p.bind(0, in.value());
  (void)p.bind(1, out.value());
  const uint32_t push[2] = {kN, mode};
  if (!p.dispatch(kN / 64, 1, 1, push, 8)) {  // warm-up (shader compilation)
    state.SkipWithError("dispatch failed");
    return;
  }
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    (void)p.dispatch(kN / 64, 1, 1, push, 8);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kN);
}
void BM_gpu_hg(benchmark::State& state) { gpu_kernel(state, 0); }
void BM_gpu_directional(benchmark::State& state) { gpu_kernel(state, 1); }

// ---- point light through the medium-only table -------------------------------------------------

struct PointSetup {
  Medium medium = Medium({{PhaseFunction::henyey_greenstein(0.83), Rgb(0.011, 0.013, 0.017)},
                          {PhaseFunction::henyey_greenstein(-0.35), Rgb(0.004, 0.005, 0.006)},
                          {PhaseFunction::rayleigh(), Rgb(0.002, 0.003, 0.005)}},
                         Rgb(0.001, 0.002, 0.0015));
  MediumLut lut;
  PointLight light;
  std::vector<glm::vec4> rays;  // pairs: origin + t_a, dir + t_b
  PointSetup() {
    LutOptions o;
    o.nx = 512;
    o.nz = 128;
    o.spot_layers = false;
    lut = MediumLut::build(medium, o);
    light.position = glm::dvec3(3.0, 1.5, -2.0);
    light.intensity = Rgb(1.3, 1.0, 0.7);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (uint32_t i = 0; i < kRays; ++i) {
      const glm::vec3 dir = glm::normalize(glm::vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1) + 1e-3f);
      rays.push_back(glm::vec4(10 * u(rng) - 5, 10 * u(rng) - 5, 10 * u(rng) - 5, 0.0f));
      rays.push_back(glm::vec4(dir, 1.0f + 200.0f * u(rng)));
    }
  }
};
const PointSetup& point_setup() {
  static const PointSetup s;
  return s;
}

void BM_cpu_point_lut(benchmark::State& state) {
  const PointSetup& s = point_setup();
  std::vector<Rgb> out(kRays);
  for (auto _ : state) {
    for (uint32_t i = 0; i < kRays; ++i) {
      const glm::vec4 o = s.rays[2 * i], v = s.rays[2 * i + 1];
      out[i] = inscatter_point(s.lut, s.light, glm::dvec3(o), glm::dvec3(glm::vec3(v)), double(o.w), double(v.w));
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kRays);
}

void BM_gpu_point_lut(benchmark::State& state) {
  vk::HeadlessDevice* d = device();
  if (!d) {
    state.SkipWithError("no Vulkan device");
    return;
  }
  const PointSetup& s = point_setup();
  struct Block {
    gpu::GpuMedium medium;
    gpu::GpuLight light;
  };
  auto gm = vk::make_gpu_medium(s.medium, &s.lut, int(state.range(0)) ? MEDIA_GPU_LUT_MANUAL_BILINEAR : 0);
  auto img = vk::upload_medium_lut(*d, s.lut);
  auto in = vk::Buffer::create_from(*d, std::span<const glm::vec4>(s.rays));
  auto out = vk::Buffer::create(*d, kRays * 16);
  auto ubo = vk::Buffer::create(*d, sizeof(Block), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  auto pipe = vk::ComputePipeline::create(*d, point_comp_spirv,
                                          {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                           VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                                          4);
  if (!gm || !img || !in || !out || !ubo || !pipe) {
    state.SkipWithError("Vulkan setup failed");
    return;
  }
  vk::Buffer u = std::move(ubo).value();
  const Block b{gm.value(), vk::pack_gpu_light(vk::core_light(s.light), glm::dvec3(0.0), 0.0, false)};
  (void)u.upload(&b, sizeof(b));
  vk::ComputePipeline p = std::move(pipe).value();
  (void)p.bind(0, in.value());
  (void)p.bind(1, out.value());
  (void)p.bind(2, u);
  (void)p.bind(3, img.value());
  const uint32_t n = kRays;
  if (!p.dispatch_with(n, kRays / 64)) {
    state.SkipWithError("dispatch failed");
    return;
  }
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    (void)p.dispatch_with(n, kRays / 64);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kRays);
}

BENCHMARK(BM_cpu_hg)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gpu_hg)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_cpu_directional)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gpu_directional)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_cpu_point_lut)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gpu_point_lut)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  polyvol_bench::add_ratio("BM_gpu_hg/manual_time", "BM_cpu_hg", "HG phase, 2^20 evaluations: device vs one CPU thread");
  polyvol_bench::add_ratio("BM_gpu_directional/manual_time", "BM_cpu_directional",
                           "directional in-scatter, 2^20: device vs one CPU thread");
  polyvol_bench::add_ratio("BM_gpu_point_lut/0/manual_time", "BM_cpu_point_lut",
                           "point light via the table (hardware bilinear), 2^16 rays x 3 channels");
  polyvol_bench::add_ratio("BM_gpu_point_lut/1/manual_time", "BM_cpu_point_lut",
                           "point light via the table (manual bilinear), 2^16 rays x 3 channels");
  return polyvol_bench::run(argc, argv);
}
