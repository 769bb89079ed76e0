// SPDX-License-Identifier: Apache-2.0
// GPU vs C++ for the point-light table of any attenuation model (media/tables/point_light_table.h,
// kernels/light_table_lookup.h): the table packed as fp32 (PointLightTable::pack_gpu) in a storage
// buffer, the GLSL light_table_segment (tests/gpu/light_table.comp) against the double
// PointLightTable::lookup_segment on the SAME table — 1e5 random segments per attenuation model
// (none, inverse-square through the table, polynomial, inverse polynomial with its clamp kink, i.e.
// a two-block table), h ∈ [0, R), eyes inside and outside, segments short and long, from the eye,
// to and near the exit, across the kinks, optical depths σ_t R up to 48.
//
// The error bound (derived here from Vulkan's precision rules, as in gpu_point_test.cpp; not
// fitted to what is measured).  ε = 2^-24; one ulp ≤ 2ε relative; Vulkan: +, −, · correctly
// rounded, x/y 2.5 ulp, sqrt 3 ulp (inversesqrt 2 and the reciprocal), exp(x) 3 + 2|x| ulp,
// log(x) 3 ulp, or 2^-21 absolute inside [0.5, 2].  The GPU evaluates the same kernel as the C++
// side (one source), on fp32 inputs that the C++ side reads exactly (h, t0, t_begin, t_end are
// floats here, the table's R and h_min float-exact), so every difference is the GPU's rounding of
// the kernel's steps plus the fp32 storage of the table; each step's rounding is propagated to
// first order with the EXACT sensitivity of the result (computed in double from the kernel on the
// table's data).  Per endpoint x (one channel; E = E_loc + E_kink, E_loc = e^{λ − σ(t + r)} Π,
// E_kink = e^{κ − σ(t + r + Δp)} before a kink):
//   geometry   r 7ε (two squares, a sum, the sqrt), p = x + r or h²/(r − x) 14ε, q = log(p/h)
//              27ε + 6ε|q| absolute (p/h 19ε, log 2^-21 = 8ε or 3 ulp), η and ρ = acosh_ratio
//              2^-21 + 30ε·η absolute (log1p's log over ≥ 1, the sqrt and five roundings), t + r
//              3ε(|t0| + |x|) + 9εr absolute, Δp_exit 7.5εX (+ εR²/X where R is not
//              float-exact) + 6εΔp, a kink's Δp = p_end − p: p_end (δρ + exp + 3ε) + 14εp + εΔp;
//   columns    w = (q + …)/slope: (δq + δη + δρ)/slope + 8ε(1 + |w|); s = atanh(w tanh β)/β:
//              |ds/dw| δw + 28ε (log1p, the division, tanh β's rounding); a = (s + 1)/Δs − cell:
//              δs/Δs + 7ε (idx + 1);
//   rows       y = φ⁻¹(η/η_max)(rows − 1): |dy/dη| δη + 16ε y;
//   λ          |∂λ/∂a| δa + |∂λ/∂y| δy (the exact slopes of the interpolant: Hermite in a, the
//              Lagrange weights' derivatives in y) + 21ε M, M = Σ_rows |w_j| Σ_k |c_jk| (the fp32
//              coefficients ε, Horner 6ε, the weights 6ε, the row sum 8ε); κ likewise;
//   exponent   the argument's rounding ε(|λ| + 3σ(t + r)) (σ_t stored as fp32: ε more), and exp's
//              3 + 2|arg| ulp;
//   Π          Σ_k |∂ log Π/∂ log m_k| ρ (ρ = the moments' bound of kernels/light_table_lookup.h
//              item 1, plus 16ε for Gauss-2's own ~15 roundings pushed back onto its inputs),
//              + |∂ log Π/∂ log p| 14ε + |∂ log Π/∂ log Δp| δΔp/Δp + |∂ log Π/∂ log σ| ε + 25ε
//              (two smooth factors ≤ 20ε, the final products 5ε);
//   the sum    2ε E; and where a float may be flushed (Vulkan allows denormals to be flushed):
//              2^-125 max(1, Π) absolute.
// Near a kink node (within 4δs) the fp32 cell index may fall on the other piece: + the jump
// |E_left − E_right| of the two pieces' formulas at the node (the table's own continuity error).
// The segment's input t − t0 rounds by ε|x| (or, clipped to the range, X_u by δX_u), moving the
// endpoint: + I(x) δx with I = σsp A e^{−σ(t + r)} the integrand there (dE/dx = −I).  Then
//   |L_gpu − L_cpu| ≤ δE_a + δE_b + I(x_a) δx_a + I(x_b) δx_b.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include "gpu_light_table_test_shaders.h"
#include "gpu_test_util.h"
#include "media/tables/point_light_table.h"

namespace media {
namespace {

namespace k = kernels;
using gpu_test::eps_f;
using Shape = k::LightTableShape<double>;
using Row = k::LightTableRow<double>;
using Point = k::LightTablePoint<double>;

constexpr double kUlp = 2.0 * eps_f;           // one fp32 ulp, relative, at most
constexpr double kLogAbs = 4.76837158203125e-7;  // 2^-21
constexpr double kFlush = 2.350988701644575e-38; // 2^-125

struct Case {
  const char* name;
  Medium medium;
  Attenuation att;
  double range;
};

std::vector<Case> cases() {
  const Medium thin({{PhaseFunction::henyey_greenstein(0.6), Rgb(0.010, 0.010, 0.15)},
                     {PhaseFunction::rayleigh(), Rgb(0.004, 0.004, 0.05)}},
                    Rgb(0.006, 0.006, 0.10));  // σ_t = 0.02, 0.02 (shared), 0.3
  const Medium thick({{PhaseFunction::henyey_greenstein(0.8), Rgb(0.06, 0.3, 2.0)},
                      {PhaseFunction::henyey_greenstein(-0.3), Rgb(0.02, 0.1, 0.5)}},
                     Rgb(0.02, 0.1, 0.5));  // σ_t = 0.1, 0.5, 3 (σ_t R = 1.6, 8, 48)
  const Medium peaked({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.03, 0.15, 0.6)},
                       {PhaseFunction::mie_hazy(), Rgb(0.01, 0.02, 0.2)}},
                      Rgb(0.01, 0.03, 0.2));
  return {{"none", thin, Attenuation::none(), 16.0},
          {"inverse_square", thick, Attenuation::inverse_square(), 16.0},
          {"polynomial", thin, Attenuation::polynomial(0.1, 0.05, 0.004), HUGE_VAL},  // range = r0
          {"inverse_polynomial (kink)", peaked, Attenuation::inverse_polynomial(0.2, 0.3, 0.1, 0.05), 16.0}};
}

// Exact derivative of the 4-point Lagrange weights (kernels::light_table_row_weights) in y.
void lagrange_derivative(double t, double d[4]) {
  d[0] = -((t - 2) * (t - 3) + (t - 1) * (t - 3) + (t - 1) * (t - 2)) / 6.0;
  d[1] = ((t - 2) * (t - 3) + t * (t - 3) + t * (t - 2)) / 2.0;
  d[2] = -((t - 1) * (t - 3) + t * (t - 3) + t * (t - 1)) / 2.0;
  d[3] = ((t - 1) * (t - 2) + t * (t - 2) + t * (t - 1)) / 6.0;
}

// The moments' relative bound ρ (kernels/light_table_lookup.h item 1) plus Gauss-2's own roundings.
double moment_bound(double z) {
  const double dexp = (3.0 + 2.0 * z) * kUlp;
  double rho;
  if (z < 6.0) {
    rho = dexp + 21.0 * eps_f;
  } else {
    double m[5];
    k::light_table_exp_moments<double>(z, m[0], m[1], m[2], m[3], m[4]);
    rho = 1.4 * (14.0 * eps_f + dexp * std::min(1.0, std::exp(-z) / (z * m[4])));
  }
  return rho + 16.0 * eps_f;
}

struct Tester {
  const PointLightTable& table;
  const Medium& medium;
  const Attenuation& att;
  const Shape& shape;
  bool range_exact;  // R and R_u are float-exact

  double data(int i) const { return table.data()[std::size_t(i)]; }

  // Π from given moments (the kernel's light_table_prefactor with m_k supplied).
  double prefactor_m(const Row& row, bool clamped, double p, double dp, double dp_exit, const double m[4]) const {
    double t1, t2, w1, dl;
    k::light_table_gauss2<double>(m[0], m[1], m[2], m[3], t1, t2, w1);
    const double y1 = dp * t1, y2 = dp * t2;
    const double f1 = k::light_table_smooth_factor<double>(shape, row.h, row.p_exit, clamped, p + y1, dp_exit - y1, dl);
    const double f2 = k::light_table_smooth_factor<double>(shape, row.h, row.p_exit, clamped, p + y2, dp_exit - y2, dl);
    return (w1 * f1 + (1.0 - w1) * f2) * (dp * m[0]);
  }
  double prefactor(const Row& row, bool clamped, double p, double dp, double dp_exit, double sigma) const {
    return k::light_table_prefactor<double>(shape, row.h, row.p_exit, clamped, p, dp, dp_exit, sigma);
  }

  // E of channel c with the point's cell/piece given (for the kink-node jumps).
  double endpoint_forced(const Row& row, const Point& pt, int cell, double a, int piece, int c) const {
    double kink;
    auto dfn = [this](int i) { return data(i); };
    const double lam = k::light_table_lambda<double>(dfn, shape, row, cell, a, piece, c, true, kink);
    const double dp = piece == 2 || row.inner == 0 ? pt.dp_exit : std::max(k::light_table_p_end<double>(row, piece) - pt.p, 0.0);
    const double sig = shape.sigma_t[c];
    double v = std::exp(lam - sig * pt.tr) * prefactor(row, row.inner != 0 && piece == 1, pt.p, dp, pt.dp_exit, sig);
    if (row.inner != 0 && piece < 2) v += std::exp(kink - sig * (pt.tr + dp));
    return v;
  }

  // The endpoint term E (double, the kernel) and the bound on |E_gpu − E| per channel.
  void endpoint_bound(const Row& row, double x, double t0, double e_out[3], double bound[3]) const {
    const Point pt = k::light_table_point<double>(shape, row, x, t0);
    const double X = row.x_end, R = shape.range;
    // Coordinates.
    const double d_eta = kLogAbs + 30.0 * eps_f * row.eta, d_rho = row.inner ? kLogAbs + 30.0 * eps_f * row.rho : 0.0;
    const double d_q = 27.0 * eps_f + 6.0 * eps_f * std::abs(pt.q);
    const double slope = k::light_table_slope<double>(shape, row, row.inner ? pt.piece : 0);
    const double w = std::clamp(k::light_table_w_from_q<double>(shape, row, pt.q), -1.0, 1.0);
    const double d_w = (d_q + d_eta + d_rho) / slope + 8.0 * eps_f * (1.0 + std::abs(w));
    const double yw = w * shape.tb;
    const double dsdw = shape.beta > 0.0 ? shape.tb / (shape.beta * (1.0 - yw * yw)) : 1.0;
    const double d_s = dsdw * d_w + 28.0 * eps_f;
    const double idx = (pt.s + 1.0) / shape.ds;
    const double d_a = d_s / shape.ds + 7.0 * eps_f * (idx + 1.0);
    const double coord = row.inner ? row.rho : row.eta;
    const double hc = 1e-7 * std::max(coord, 1e-12);
    const double dydc = (k::light_table_row_index<double>(shape, row.block, coord + hc) -
                         k::light_table_row_index<double>(shape, row.block, std::max(coord - hc, 0.0))) /
                        (coord + hc - std::max(coord - hc, 0.0));
    const double d_y = std::abs(dydc) * (row.inner ? d_rho : d_eta) + 16.0 * eps_f * row.y;
    const double d_tr = 3.0 * eps_f * (std::abs(t0) + std::abs(x)) + 9.0 * eps_f * pt.r;
    const bool kink_piece = row.inner != 0 && pt.piece < 2;
    double d_dp;
    if (!kink_piece) {
      d_dp = 7.5 * eps_f * X + (range_exact ? 0.0 : eps_f * R * R / std::max(X, 1e-300)) + 6.0 * eps_f * pt.dp;
    } else {
      const double pe = k::light_table_p_end<double>(row, pt.piece);
      d_dp = pe * (d_rho + (3.0 + 2.0 * row.rho) * kUlp + 3.0 * eps_f) + 14.0 * eps_f * pt.p + eps_f * pt.dp;
    }
    const bool clamped = row.inner != 0 && pt.piece == 1;
    // Row weight derivatives.
    double dw[4] = {0, 0, 0, 0};
    lagrange_derivative(row.y - double(row.j0), dw);
    const int cells = shape.columns - 1;
    for (int c = 0; c < 3; ++c) {
      e_out[c] = 0.0;
      bound[c] = 0.0;
      if (!shape.alive[c]) continue;
      const double sig = shape.sigma_t[c];
      if (!(pt.dp_exit > 0.0)) {
        // Beyond the exit in double; the GPU may still see a sliver of length ≤ δΔp: bounded by
        // the integrand over it (below).
        continue;
      }
      // λ, κ and their slopes from the coefficients.
      double lam = 0, dlda = 0, dldy = 0, M = 0, kap = 0, dkdy = 0, Mk = 0;
      for (int j = 0; j < row.nrows; ++j) {
        const int rr = row.j0 + j;
        const int o = shape.coef_offset[row.block] + ((rr * cells + pt.cell) * 3 + c) * 4;
        const double c0 = data(o), c1 = data(o + 1), c2 = data(o + 2), c3 = data(o + 3), a = pt.a;
        const double v = c0 + a * (c1 + a * (c2 + a * c3));
        lam += row.w[j] * v;
        dlda += row.w[j] * (c1 + a * (2.0 * c2 + 3.0 * a * c3));
        dldy += dw[j] * v;
        M += std::abs(row.w[j]) * (std::abs(c0) + std::abs(c1) + std::abs(c2) + std::abs(c3));
        if (kink_piece) {
          const double kv = data(shape.kink_offset + (rr * 2 + pt.piece) * 3 + c);
          kap += row.w[j] * kv;
          dkdy += dw[j] * kv;
          Mk += std::abs(row.w[j]) * std::abs(kv);
        }
      }
      const double dp = pt.dp;
      const double Pi = prefactor(row, clamped, pt.p, dp, pt.dp_exit, sig);
      const double arg = lam - sig * pt.tr;
      const double e_loc = std::exp(arg) * Pi;
      const double e_kink = kink_piece ? std::exp(kap - sig * (pt.tr + dp)) : 0.0;
      e_out[c] = e_loc + e_kink;
      double b = 0.0;
      if (Pi > 0.0) {
        const double d_lam = std::abs(dlda) * d_a + std::abs(dldy) * d_y + 21.0 * eps_f * M;
        const double d_arg = d_lam + sig * d_tr + eps_f * (std::abs(lam) + 4.0 * sig * pt.tr);
        const double d_exp = (3.0 + 2.0 * std::abs(arg)) * kUlp;
        // Π's sensitivities (central differences, relative step 1e-6).
        const double z = sig * dp, hs = 1e-6;
        double m[5];
        k::light_table_exp_moments<double>(z, m[0], m[1], m[2], m[3], m[4]);
        double sm = 0.0;
        for (int q = 0; q < 4; ++q) {
          double mp[4] = {m[0], m[1], m[2], m[3]}, mm[4] = {m[0], m[1], m[2], m[3]};
          mp[q] *= 1.0 + hs;
          mm[q] *= 1.0 - hs;
          sm += std::abs(prefactor_m(row, clamped, pt.p, dp, pt.dp_exit, mp) -
                         prefactor_m(row, clamped, pt.p, dp, pt.dp_exit, mm)) / (2.0 * hs * Pi);
        }
        auto slog = [&](double pp, double dd, double de, double ss, double pp2, double dd2, double de2, double ss2) {
          return std::abs(prefactor(row, clamped, pp, dd, de, ss) - prefactor(row, clamped, pp2, dd2, de2, ss2)) /
                 (2.0 * hs * Pi);
        };
        const double s_p = slog(pt.p * (1 + hs), dp, pt.dp_exit, sig, pt.p * (1 - hs), dp, pt.dp_exit, sig);
        // Δp and Δp_exit move together on the last piece; before a kink only Δp is computed anew.
        const double s_dp = kink_piece ? slog(pt.p, dp * (1 + hs), pt.dp_exit, sig, pt.p, dp * (1 - hs), pt.dp_exit, sig)
                                       : slog(pt.p, dp * (1 + hs), pt.dp_exit * (1 + hs), sig, pt.p, dp * (1 - hs),
                                              pt.dp_exit * (1 - hs), sig);
        const double s_sig = slog(pt.p, dp, pt.dp_exit, sig * (1 + hs), pt.p, dp, pt.dp_exit, sig * (1 - hs));
        const double d_pi = sm * moment_bound(z) + s_p * 14.0 * eps_f + s_dp * d_dp / dp + s_sig * eps_f + 25.0 * eps_f;
        b += e_loc * (d_arg + d_exp + d_pi);
      }
      if (kink_piece) {
        const double d_kap = std::abs(dkdy) * d_y + 21.0 * eps_f * Mk;
        const double argk = kap - sig * (pt.tr + dp);
        b += e_kink * (d_kap + sig * (d_tr + d_dp) + eps_f * (std::abs(kap) + 4.0 * sig * (pt.tr + dp)) +
                       (3.0 + 2.0 * std::abs(argk)) * kUlp);
      }
      b += 2.0 * eps_f * e_out[c] + kFlush * std::max(1.0, Pi) * 2.0;
      // Near a kink node the fp32 cell may be the neighbour's: the two pieces' jump there.
      if (row.inner != 0) {
        for (int node : {shape.i_lo, shape.i_hi}) {
          const double sn = -1.0 + node * shape.ds;
          if (std::abs(pt.s - sn) <= 4.0 * d_s + 2.0 * shape.ds * 7.0 * eps_f * (idx + 1.0)) {
            const double left = endpoint_forced(row, pt, node - 1, 1.0, k::light_table_piece_of_cell<double>(shape, 1, node - 1), c);
            const double right = endpoint_forced(row, pt, node, 0.0, k::light_table_piece_of_cell<double>(shape, 1, node), c);
            b += std::abs(left - right);
          }
        }
      }
      bound[c] = b;
    }
  }

  // The integrand σsp A e^{−σ(t + r)} at x on the row (the in-scatter density per unit length).
  void integrand(const Row& row, double x, double t0, double out[3]) const {
    const double r = std::sqrt(row.h * row.h + x * x);
    const Rgb sp = medium.sigma_s_phase(-x / r);
    const double a = r <= shape.range_user * (1 + 1e-12) ? att.evaluate(r) : 0.0;
    for (int c = 0; c < 3; ++c) out[c] = shape.alive[c] ? sp[c] * a * std::exp(-shape.sigma_t[c] * (t0 + x + r)) : 0.0;
  }
};

TEST(GpuLightTable, MatchesCppThroughTheSameTable) {
  POLYVOL_REQUIRE_DEVICE();
  vk::HeadlessDevice& dev = gpu_test::device();
  const std::size_t n = 100000;
  bool all_ok = true;
  for (const Case& cs : cases()) {
    const auto t_start = std::chrono::steady_clock::now();
    PointLightTableOptions opt;
    opt.h_min = 1.0 / 64.0;  // float-exact
    const PointLightTable table(cs.medium, cs.att, cs.range, opt);
    const Shape& shape = table.shape();
    const double Ru = table.range(), R = table.table_range();
    const bool range_exact = double(float(R)) == R && double(float(Ru)) == Ru;
    const double r1 = table.kink_radius();
    if (std::string(cs.name).find("kink") != std::string::npos) {
      ASSERT_EQ(table.blocks(), 2) << cs.name;
    }

    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::vector<glm::vec4> segs(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = uni(rng);
      double h;
      if (i % 10 < 7) h = shape.h_min * std::pow(Ru / shape.h_min, u) * 0.999;
      else if (i % 10 == 7) h = shape.h_min * u;
      else h = Ru * (1.0 - std::pow(10.0, -4.0 * u));
      const float hf = float(h);
      const double he = std::max(double(hf), shape.h_min);
      const double Xu = std::sqrt(std::max((Ru - he) * (Ru + he), 0.0));
      const double t0 = (3.0 * uni(rng) - 1.5) * R;
      double xa, xb;
      const int kind = int((i / 10) % 10);
      if (kind < 4) {
        xa = (2.2 * uni(rng) - 1.1) * Xu;
        xb = (2.2 * uni(rng) - 1.1) * Xu;
        if (xb < xa) std::swap(xa, xb);
      } else if (kind < 6) {
        xa = -t0;
        xb = (2.2 * uni(rng) - 1.1) * Xu;
        if (xb < xa) xb = xa + (1.1 * Xu - xa) * uni(rng);
      } else if (kind == 6) {
        xa = (2.0 * uni(rng) - 1.0) * Xu;
        xb = xa + Xu * std::pow(10.0, -1.0 - 4.0 * uni(rng));
      } else if (kind == 7) {
        xa = (2.0 * uni(rng) - 1.0) * Xu;
        xb = 1.5 * Xu;
      } else if (kind == 8 && r1 > he) {
        const double K = std::sqrt((r1 - he) * (r1 + he)) * (uni(rng) < 0.5 ? -1.0 : 1.0);
        xa = K * (1.0 + 2e-3 * (uni(rng) - 0.5));
        xb = xa + Xu * std::pow(10.0, -4.0 * uni(rng));
      } else {
        xa = Xu * (1.0 - std::pow(10.0, -1.0 - 5.0 * uni(rng)));
        xb = 1.1 * Xu;
      }
      const float t0f = float(t0);
      float tb = float(t0f + xa), te = float(t0f + xb);
      if (!(te > tb)) te = std::nextafter(tb, HUGE_VALF);
      segs[i] = glm::vec4(hf, t0f, tb, te);
    }

    const PointLightTable::GpuPacked packed = table.pack_gpu();
    std::vector<unsigned char> bytes(packed.bytes());
    std::memcpy(bytes.data(), &packed.header, sizeof(packed.header));
    std::memcpy(bytes.data() + sizeof(packed.header), packed.data.data(), packed.data.size() * sizeof(float));
    auto tbuf = vk::Buffer::create_from(dev, std::span<const unsigned char>(bytes));
    POLYVOL_ASSERT_OK(tbuf);
    auto in = vk::Buffer::create_from(dev, std::span<const glm::vec4>(segs));
    POLYVOL_ASSERT_OK(in);
    auto out = vk::Buffer::create(dev, n * 3 * 16);
    POLYVOL_ASSERT_OK(out);
    auto pipe = vk::ComputePipeline::create(dev, light_table_comp_spirv,
                                            {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                             VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                                            4);
    POLYVOL_ASSERT_OK(pipe);
    vk::ComputePipeline p = std::move(pipe).value();
    POLYVOL_ASSERT_OK(p.bind(0, in.value()));
    POLYVOL_ASSERT_OK(p.bind(1, out.value()));
    POLYVOL_ASSERT_OK(p.bind(2, tbuf.value()));
    POLYVOL_ASSERT_OK(p.dispatch_with(uint32_t(n), uint32_t((n + 63) / 64)));
    auto gv = out.value().download_vector<float>(n * 12);
    POLYVOL_ASSERT_OK(gv);
    const std::vector<float>& g = gv.value();
    const double t_gpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    const Tester tester{table, cs.medium, cs.att, shape, range_exact};
    double max_ratio = 0.0, max_rel = 0.0, max_rel_bound = 0.0, max_rel_start = 0.0;
    std::size_t fails = 0, n_kinky = 0, n_nonzero = 0, n_clear = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const glm::vec4 sg = segs[i];
      const double h = sg.x, t0 = sg.y, tb = sg.z, te = sg.w;
      const Rgb cpu = table.lookup_segment(Rgb(1.0), h, t0, tb, te);
      double bound[3] = {0, 0, 0}, kappa[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, e_start[3] = {0, 0, 0};
      bool far[3] = {false, false, false};
      if (h < Ru) {
        const double he = std::max(h, shape.h_min);
        const Row row = k::light_table_row<double>(shape, he, true);
        const double xa = std::clamp(tb - t0, -row.x_user, row.x_user), xb = std::clamp(te - t0, -row.x_user, row.x_user);
        if (xb > xa) {
          double ea[3], eb[3], ba[3], bb[3], ia[3], ib[3];
          tester.endpoint_bound(row, xa, t0, ea, ba);
          tester.endpoint_bound(row, xb, t0, eb, bb);
          tester.integrand(row, xa, t0, ia);
          tester.integrand(row, xb, t0, ib);
          const double dXu = 7.5 * eps_f * row.x_user +
                             (range_exact ? 0.0 : eps_f * Ru * Ru / std::max(row.x_user, 1e-300));
          const double dxa = (xa == -row.x_user || xa == row.x_user) ? dXu : eps_f * std::abs(xa);
          const double dxb = (xb == -row.x_user || xb == row.x_user) ? dXu : eps_f * std::abs(xb);
          // Just beyond the exit in double, a sliver ≤ δΔp_exit may remain in fp32.
          const double sliver = 7.5 * eps_f * row.x_end + (range_exact ? 0.0 : eps_f * R * R / std::max(row.x_end, 1e-300));
          for (int c = 0; c < 3; ++c) {
            bound[c] = ba[c] + bb[c] + ia[c] * (dxa + sliver) + ib[c] * (dxb + sliver);
            kappa[c] = (ea[c] + eb[c]) / (ea[c] - eb[c]);  // the difference's amplification
            e_start[c] = ea[c];
            far[c] = row.x_end - xa > 1e-3 * row.x_end && ia[c] > 0.0;
          }
          if (row.inner) ++n_kinky;
        }
      }
      for (int c = 0; c < 3; ++c) {
        const double got = g[i * 12 + std::size_t(c)];
        const double err = std::abs(got - cpu[c]);
        if (cpu[c] > 0.0) ++n_nonzero;
        const double ratio = err / std::max(bound[c], 1e-300);
        if (err > 0.0) max_ratio = std::max(max_ratio, ratio);
        // Segments starting more than 1e-3 X before the exit (nearer, x's own fp32 position is a
        // visible fraction of what is left): relative to the in-scatter from the start on.
        if (far[c] && e_start[c] > 1e-30) max_rel_start = std::max(max_rel_start, err / e_start[c]);
        if (cpu[c] > 1e-30 && kappa[c] <= 2.0) {  // well-conditioned segments (κ ≤ 2)
          max_rel = std::max(max_rel, err / cpu[c]);
          max_rel_bound = std::max(max_rel_bound, bound[c] / cpu[c]);
          ++n_clear;
        }
        if (!(err <= bound[c]) || !std::isfinite(got)) {
          if (fails < 8) {
            std::printf("[gpu] %s: segment %zu channel %d over the bound: h %.9g t0 %.9g [%.9g, %.9g] gpu %.9g cpu %.9g "
                        "err %.3g bound %.3g (E_a gpu %.9g, E_b gpu %.9g)\n",
                        cs.name, i, c, h, t0, tb, te, got, cpu[c], err, bound[c], double(g[i * 12 + 4 + c]),
                        double(g[i * 12 + 8 + c]));
          }
          ++fails;
        }
      }
    }
    const double t_all = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::printf("[gpu] light table %-26s %d block(s), %zu segments (%zu in the inner block), %zu non-zero channel "
                "values: max |gpu - cpu| / bound %.3f; starting >= 1e-3 X before the exit: max |gpu - cpu| / E(x_a) %.3g; on the %zu with kappa <= 2 "
                "max relative error %.3g (bound up to %.3g; the large ones start within ~1e-4 X of the exit); %.1f s (build + "
                "GPU %.1f s)\n",
                cs.name, table.blocks(), n, n_kinky, n_nonzero, max_ratio, max_rel_start, n_clear, max_rel, max_rel_bound,
                t_all, t_gpu);
    EXPECT_GT(n_clear, n / 2) << cs.name;
    EXPECT_EQ(fails, 0u) << cs.name;
    all_ok = all_ok && fails == 0;
  }
  EXPECT_TRUE(all_ok);
  EXPECT_NO_VALIDATION_MESSAGES();
}

}  // namespace
}  // namespace media
