#include "p3dx/localization/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "p3dx/geometry/sincos.hpp"
#include "p3dx/localization/resampling.hpp"
#include "p3dx/robot/p3dx_params.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace p3dx::localization {

using geometry::Pose2;
using geometry::wrapAngle;

namespace {

constexpr int kMaxConeRays = 9;

void require(bool ok, const char* field, double value, const char* what) {
  if (!ok) {
    throw std::invalid_argument(std::string("McLParams.") + field + " " + what + ", got " +
                                std::to_string(value));
  }
}

// endPointCells' pass, kLanes end points a vector (GCC's and Clang's vector extensions: SSE2 or
// NEON for two doubles, AVX2 for four), without branches: the same operations in the same order
// as the scalar loop and LikelihoodField::indexAt, multiplies and adds apart (no FMA), so the
// same bits and cells. Returns how many points it did (a multiple of kLanes).
template <int kLanes>
struct Lanes {
  using D [[gnu::vector_size(8 * kLanes)]] = double;
  using I [[gnu::vector_size(4 * kLanes)]] = std::int32_t;
};

template <int kLanes>
[[gnu::always_inline]] inline std::size_t endPointCellsLanes(
    const LikelihoodField::GridPose& g, const double* xs, const double* ys, const double* uxs,
    const double* uys, std::size_t n, double width, double height, double* eus, double* evs,
    double* dus, double* dvs, int* idxs) {
  using D = typename Lanes<kLanes>::D;
  using I = typename Lanes<kLanes>::I;
  // The pose in locals: the stores below could alias g as far as the compiler knows.
  const double u0 = g.u0, v0 = g.v0, uu_x = g.uu_x, uu_y = g.uu_y, vv_x = g.vv_x, vv_y = g.vv_y;
  const D zero = D{} + 0.0, outside = D{} - 1.0;
  const D w_last = D{} + (width - 1.0), h_last = D{} + (height - 1.0);
  std::size_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    // Unaligned loads and stores by memcpy (no lambdas: they would not take the AVX2 target).
    D x, y, ux, uy;
    std::memcpy(&x, xs + k, sizeof x);
    std::memcpy(&y, ys + k, sizeof y);
    std::memcpy(&ux, uxs + k, sizeof ux);
    std::memcpy(&uy, uys + k, sizeof uy);
    // (u0 + uu_x x) + uu_y y, as indexAt's callers evaluate it: the same bits.
    const D u = (u0 + uu_x * x) + uu_y * y;
    const D v = (v0 + vv_x * x) + vv_y * y;
    const D du = uu_x * ux + uu_y * uy, dv = vv_x * ux + vv_y * uy;
    std::memcpy(eus + k, &u, sizeof u);
    std::memcpy(evs + k, &v, sizeof v);
    std::memcpy(dus + k, &du, sizeof du);
    std::memcpy(dvs + k, &dv, sizeof dv);
    const auto inside = (u >= 0.0) & (v >= 0.0) & (u < width) & (v < height);
    // Truncated after clamping into the map (NaN and far points convert to something), then
    // row * width + column in doubles (exact below 2^53), -1 outside, and to ints.
    D uc = u >= 0.0 ? u : zero, vc = v >= 0.0 ? v : zero;
    uc = uc < w_last ? uc : w_last;
    vc = vc < h_last ? vc : h_last;
    const D col = __builtin_convertvector(__builtin_convertvector(uc, I), D);
    const D row = __builtin_convertvector(__builtin_convertvector(vc, I), D);
    const D idx = inside ? row * width + col : outside;
    const I idx32 = __builtin_convertvector(idx, I);
    std::memcpy(idxs + k, &idx32, sizeof idx32);
  }
  return k;
}

#if defined(__x86_64__)
// Four a vector, for CPUs with AVX2 (chosen at run time: the baseline build has SSE2 only).
[[gnu::target("avx2")]] std::size_t endPointCellsAvx2(const LikelihoodField::GridPose& g,
                                                      const double* xs, const double* ys,
                                                      const double* uxs, const double* uys,
                                                      std::size_t n, double width, double height,
                                                      double* eus, double* evs, double* dus,
                                                      double* dvs, int* idxs) {
  return endPointCellsLanes<4>(g, xs, ys, uxs, uys, n, width, height, eus, evs, dus, dvs, idxs);
}

// Eight a vector, for CPUs with AVX-512 (F and DQ), in intrinsics: GCC 12 makes scalar code of the
// template's 512-bit comparisons; the conversions' zero-masked forms, whose plain ones GCC 12
// warns about (an uninitialized source). The same operations in the same order. AVX-512F brings
// FMA, which GCC would contract the multiplies and adds into (other bits): contraction off.
#if defined(__clang__)
#define P3DX_NO_FP_CONTRACT
#else
#define P3DX_NO_FP_CONTRACT gnu::optimize("fp-contract=off")
#endif
[[gnu::target("avx512f,avx512dq"), P3DX_NO_FP_CONTRACT]] std::size_t endPointCellsAvx512(
    const LikelihoodField::GridPose& g, const double* xs, const double* ys, const double* uxs,
    const double* uys, std::size_t n, double width, double height, double* eus, double* evs,
    double* dus, double* dvs, int* idxs) {
#if defined(__clang__)
#pragma clang fp contract(off)
#endif
  const __m512d u0 = _mm512_set1_pd(g.u0), v0 = _mm512_set1_pd(g.v0);
  const __m512d uu_x = _mm512_set1_pd(g.uu_x), uu_y = _mm512_set1_pd(g.uu_y);
  const __m512d vv_x = _mm512_set1_pd(g.vv_x), vv_y = _mm512_set1_pd(g.vv_y);
  const __m512d zero = _mm512_setzero_pd(), outside = _mm512_set1_pd(-1.0);
  const __m512d w = _mm512_set1_pd(width), h = _mm512_set1_pd(height);
  const __m512d w_last = _mm512_set1_pd(width - 1.0), h_last = _mm512_set1_pd(height - 1.0);
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    const __m512d x = _mm512_loadu_pd(xs + k), y = _mm512_loadu_pd(ys + k);
    const __m512d ux = _mm512_loadu_pd(uxs + k), uy = _mm512_loadu_pd(uys + k);
    const __m512d u =
        _mm512_add_pd(_mm512_add_pd(u0, _mm512_mul_pd(uu_x, x)), _mm512_mul_pd(uu_y, y));
    const __m512d v =
        _mm512_add_pd(_mm512_add_pd(v0, _mm512_mul_pd(vv_x, x)), _mm512_mul_pd(vv_y, y));
    _mm512_storeu_pd(eus + k, u);
    _mm512_storeu_pd(evs + k, v);
    _mm512_storeu_pd(dus + k, _mm512_add_pd(_mm512_mul_pd(uu_x, ux), _mm512_mul_pd(uu_y, uy)));
    _mm512_storeu_pd(dvs + k, _mm512_add_pd(_mm512_mul_pd(vv_x, ux), _mm512_mul_pd(vv_y, uy)));
    const __mmask8 u_pos = _mm512_cmp_pd_mask(u, zero, _CMP_GE_OQ);
    const __mmask8 v_pos = _mm512_cmp_pd_mask(v, zero, _CMP_GE_OQ);
    const __mmask8 inside =
        u_pos & v_pos & _mm512_cmp_pd_mask(u, w, _CMP_LT_OQ) & _mm512_cmp_pd_mask(v, h, _CMP_LT_OQ);
    __m512d uc = _mm512_mask_blend_pd(u_pos, zero, u), vc = _mm512_mask_blend_pd(v_pos, zero, v);
    uc = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(uc, w_last, _CMP_LT_OQ), w_last, uc);
    vc = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(vc, h_last, _CMP_LT_OQ), h_last, vc);
    const __m512d col = _mm512_maskz_cvtepi32_pd(0xFF, _mm512_maskz_cvttpd_epi32(0xFF, uc));
    const __m512d row = _mm512_maskz_cvtepi32_pd(0xFF, _mm512_maskz_cvttpd_epi32(0xFF, vc));
    const __m512d idx =
        _mm512_mask_blend_pd(inside, outside, _mm512_add_pd(_mm512_mul_pd(row, w), col));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(idxs + k), _mm512_maskz_cvttpd_epi32(0xFF, idx));
  }
  return k;
}
#undef P3DX_NO_FP_CONTRACT
#endif

}  // namespace

void validate(const McLParams& p) {
  require(p.num_particles >= 1, "num_particles", p.num_particles, "must be >= 1");
  require(p.init_std_x >= 0.0, "init_std_x", p.init_std_x, "must be >= 0");
  require(p.init_std_y >= 0.0, "init_std_y", p.init_std_y, "must be >= 0");
  require(p.init_std_theta >= 0.0, "init_std_theta", p.init_std_theta, "must be >= 0");
  require(p.motion.alpha1 >= 0.0, "motion.alpha1", p.motion.alpha1, "must be >= 0");
  require(p.motion.alpha2 >= 0.0, "motion.alpha2", p.motion.alpha2, "must be >= 0");
  require(p.motion.alpha3 >= 0.0, "motion.alpha3", p.motion.alpha3, "must be >= 0");
  require(p.motion.alpha4 >= 0.0, "motion.alpha4", p.motion.alpha4, "must be >= 0");
  require(p.update_min_d >= 0.0, "update_min_d", p.update_min_d, "must be >= 0");
  require(p.update_min_a >= 0.0, "update_min_a", p.update_min_a, "must be >= 0");
  require(p.field.sigma_hit > 0.0, "field.sigma_hit", p.field.sigma_hit, "must be > 0");
  require(p.field.max_dist > 0.0, "field.max_dist", p.field.max_dist, "must be > 0");
  require(p.z_hit >= 0.0, "z_hit", p.z_hit, "must be >= 0");
  require(p.z_rand > 0.0, "z_rand", p.z_rand, "must be > 0 (keeps every beam finite)");
  require(p.sonar_max_range > 0.0, "sonar_max_range", p.sonar_max_range, "must be > 0");
  require(p.max_usable_range > p.min_range, "max_usable_range", p.max_usable_range,
          "must be > min_range");
  require(p.cone_half_angle >= 0.0 && p.cone_half_angle < geometry::kPi / 2.0, "cone_half_angle",
          p.cone_half_angle, "must be in [0, pi/2)");
  require(p.cone_rays >= 1 && p.cone_rays <= kMaxConeRays, "cone_rays", p.cone_rays,
          "must be in [1, 9]");
  require(p.max_incidence > 0.0 && p.max_incidence <= geometry::kPi / 2.0, "max_incidence",
          p.max_incidence, "must be in (0, pi/2]");
  require(p.specular_weight > 0.0 && p.specular_weight <= 1.0, "specular_weight", p.specular_weight,
          "must be in (0, 1]");
  require(p.through_wall_weight > 0.0 && p.through_wall_weight <= 1.0, "through_wall_weight",
          p.through_wall_weight, "must be in (0, 1]");
  require(p.through_margin >= 0.0, "through_margin", p.through_margin, "must be >= 0");
  require(p.max_reading_age > 0.0, "max_reading_age", p.max_reading_age, "must be > 0");
  require(p.max_beams >= 0, "max_beams", p.max_beams, "must be >= 0");
  require(p.beam_exponent > 0.0, "beam_exponent", p.beam_exponent, "must be > 0");
  require(p.non_free_weight > 0.0 && p.non_free_weight <= 1.0, "non_free_weight", p.non_free_weight,
          "must be in (0, 1]");
  require(p.beam_skip_distance > 0.0, "beam_skip_distance", p.beam_skip_distance, "must be > 0");
  require(p.beam_skip_threshold >= 0.0 && p.beam_skip_threshold <= 1.0, "beam_skip_threshold",
          p.beam_skip_threshold, "must be in [0, 1]");
  require(p.beam_skip_error_threshold >= 0.0 && p.beam_skip_error_threshold <= 1.0,
          "beam_skip_error_threshold", p.beam_skip_error_threshold, "must be in [0, 1]");
  require(p.field.unknown_weight > 0.0 && p.field.unknown_weight <= 1.0, "field.unknown_weight",
          p.field.unknown_weight, "must be in (0, 1]");
  require(p.resample_threshold >= 0.0 && p.resample_threshold <= 1.0, "resample_threshold",
          p.resample_threshold, "must be in [0, 1]");
  require(p.recovery_alpha_slow >= 0.0 && p.recovery_alpha_slow <= 1.0, "recovery_alpha_slow",
          p.recovery_alpha_slow, "must be in [0, 1]");
  require(p.recovery_alpha_fast >= 0.0 && p.recovery_alpha_fast <= 1.0, "recovery_alpha_fast",
          p.recovery_alpha_fast, "must be in [0, 1]");
  require((p.recovery_alpha_slow == 0.0 && p.recovery_alpha_fast == 0.0) ||
              (p.recovery_alpha_slow > 0.0 && p.recovery_alpha_fast > p.recovery_alpha_slow),
          "recovery_alpha_fast", p.recovery_alpha_fast,
          "must exceed recovery_alpha_slow > 0 (or both 0: no recovery)");
  require(p.recovery_ratio > 0.0 && p.recovery_ratio <= 1.0, "recovery_ratio", p.recovery_ratio,
          "must be in (0, 1]");
  require(p.lost_injection >= 0.0 && p.lost_injection <= 1.0, "lost_injection", p.lost_injection,
          "must be in [0, 1]");
  require(p.recovery_candidates >= 1 && p.recovery_candidates <= 100, "recovery_candidates",
          p.recovery_candidates, "must be in [1, 100]");
  require(p.recovery_local_fraction >= 0.0 && p.recovery_local_fraction <= 1.0,
          "recovery_local_fraction", p.recovery_local_fraction, "must be in [0, 1]");
  require(p.recovery_local_std > 0.0, "recovery_local_std", p.recovery_local_std, "must be > 0");
  require(p.recovery_local_std_theta > 0.0, "recovery_local_std_theta", p.recovery_local_std_theta,
          "must be > 0");
  require(p.recovery_clearance >= 0.0 && p.recovery_clearance < p.field.max_dist,
          "recovery_clearance", p.recovery_clearance, "must be in [0, field.max_dist)");
  require(p.global_particles >= 1 && p.global_particles <= 100000, "global_particles",
          p.global_particles, "must be in [1, 100000]");
  require(p.cluster_radius > 0.0, "cluster_radius", p.cluster_radius, "must be > 0");
  require(p.cluster_switch >= 1.0, "cluster_switch", p.cluster_switch, "must be >= 1");
  require(p.recovery_weight > 0.0 && p.recovery_weight <= 1.0, "recovery_weight", p.recovery_weight,
          "must be in (0, 1]");
  require(p.sweep_turn > 0.0 && p.sweep_turn <= 4.0 * geometry::kPi, "sweep_turn", p.sweep_turn,
          "must be in (0, 4 pi]");
  require(std::isfinite(p.sweep_radius), "sweep_radius", p.sweep_radius, "must be finite");
  require(p.sweep_step > 0.0, "sweep_step", p.sweep_step, "must be > 0");
  require(p.sweep_heading_step > 0.0 && p.sweep_heading_step <= geometry::kPi / 2.0,
          "sweep_heading_step", p.sweep_heading_step, "must be in (0, pi/2]");
  require(p.sweep_sigma > 0.0, "sweep_sigma", p.sweep_sigma, "must be > 0");
  require(p.sweep_readings >= 1 && p.sweep_readings <= 1024, "sweep_readings", p.sweep_readings,
          "must be in [1, 1024]");
  require(p.sweep_refine >= 1 && p.sweep_refine <= 1000, "sweep_refine", p.sweep_refine,
          "must be in [1, 1000]");
  require(p.sweep_modes >= 1 && p.sweep_modes <= 100, "sweep_modes", p.sweep_modes,
          "must be in [1, 100]");
  require(p.sweep_min_weight > 0.0 && p.sweep_min_weight <= 1.0, "sweep_min_weight",
          p.sweep_min_weight, "must be in (0, 1]");
  require(p.sweep_std_xy >= 0.0, "sweep_std_xy", p.sweep_std_xy, "must be >= 0");
  require(p.sweep_std_theta >= 0.0, "sweep_std_theta", p.sweep_std_theta, "must be >= 0");
  require(p.path_window > 0.0 && p.path_window <= 50.0, "path_window", p.path_window,
          "must be in (0, 50] m");
  require(p.path_min_window >= 0.0 && p.path_min_window <= p.path_window, "path_min_window",
          p.path_min_window, "must be in [0, path_window]");
  require(p.path_check_every > 0.0, "path_check_every", p.path_check_every, "must be > 0");
  require(p.path_search_every >= p.path_check_every, "path_search_every", p.path_search_every,
          "must be >= path_check_every");
  require(p.path_drop >= 0.0, "path_drop", p.path_drop, "must be >= 0");
  require(p.path_drop_checks >= 1 && p.path_drop_checks <= 100, "path_drop_checks",
          p.path_drop_checks, "must be in [1, 100]");
  require(std::isfinite(p.path_radius), "path_radius", p.path_radius, "must be finite");
  require(p.path_readings >= 2 && p.path_readings <= 1024, "path_readings", p.path_readings,
          "must be in [2, 1024]");
  require(p.path_refine >= 1 && p.path_refine <= 1000, "path_refine", p.path_refine,
          "must be in [1, 1000]");
  require(std::isfinite(p.path_margin) && p.path_margin >= 0.0, "path_margin", p.path_margin,
          "must be >= 0");
  require(p.path_confirm >= 1 && p.path_confirm <= 100, "path_confirm", p.path_confirm,
          "must be in [1, 100]");
  require(p.path_clearance >= 0.0 && p.path_clearance < p.field.max_dist, "path_clearance",
          p.path_clearance, "must be in [0, field.max_dist)");
  require(p.path_check_delay >= 0.0 && p.path_check_delay <= 60.0, "path_check_delay",
          p.path_check_delay, "must be in [0, 60] s");
  try {
    validate(p.confidence);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("McLParams.confidence: ") + e.what());
  }
  if (p.kld) {
    require(p.min_particles >= 1, "min_particles", p.min_particles, "must be >= 1");
    require(p.max_particles >= p.min_particles, "max_particles", p.max_particles,
            "must be >= min_particles");
    require(p.kld_epsilon > 0.0, "kld_epsilon", p.kld_epsilon, "must be > 0");
    require(p.kld_z > 0.0, "kld_z", p.kld_z, "must be > 0");
    require(p.kld_bin_xy > 0.0, "kld_bin_xy", p.kld_bin_xy, "must be > 0");
    require(p.kld_bin_theta > 0.0, "kld_bin_theta", p.kld_bin_theta, "must be > 0");
  }
}

ParticleFilter::ParticleFilter(const map::OccupancyGrid& grid, const McLParams& params,
                               const Pose2& initial_world, std::uint64_t seed)
    : params_((validate(params), params)), field_(grid, params.field), rng_(seed) {
  cos_max_incidence_ = std::cos(params_.max_incidence);
  explained_hit_ =
      std::exp(-0.5 * std::pow(params_.beam_skip_distance / params_.field.sigma_hit, 2));
  const int n_rays = params_.cone_rays;
  for (int k = 0; k < n_rays; ++k) {
    const double a =
        n_rays == 1 ? 0.0
                    : -params_.cone_half_angle + 2.0 * params_.cone_half_angle * k / (n_rays - 1);
    cone_cos_.push_back(std::cos(a));
    cone_sin_.push_back(std::sin(a));
  }
  capacity_ = static_cast<std::size_t>(std::max(
      params_.global_particles, params_.kld ? std::max(params_.max_particles, params_.num_particles)
                                            : params_.num_particles));
  const std::size_t capacity = capacity_;
  free_cells_ = field_.freeCells(params_.recovery_clearance);
  const std::size_t cells = static_cast<std::size_t>(field_.width()) * field_.height();
  coarse_code_.resize(cells);
  coarse_drivable_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    const FieldCell& f = field_.cell(static_cast<int>(i));
    const bool free = f.state == LikelihoodField::kFreeCell;
    coarse_drivable_[i] = free && f.dist >= params_.path_clearance ? 1 : 0;
    if (!free && f.dist > params_.through_margin) {
      coarse_code_[i] = static_cast<std::uint8_t>(kCodeInside);  // the echo: from its surface
      continue;
    }
    const int q = std::min(kCodeFar, static_cast<int>(f.dist / params_.field.max_dist * kCodeFar));
    coarse_code_[i] = static_cast<std::uint8_t>(q | (f.nearest_unknown != 0 ? kCodeUnknown : 0));
  }
  // The border: the farthest end point of a search's readings from the robot (a sweep's turn,
  // or the path window behind it), and a cell.
  coarse_pad_ = static_cast<int>(std::ceil((params_.max_usable_range + 0.5 +
                                            (params_.path_check ? params_.path_window : 1.0)) /
                                           field_.resolution())) +
                1;
  padded_width_ = field_.width() + 2 * coarse_pad_;
  const std::size_t padded_cells =
      static_cast<std::size_t>(padded_width_) * (field_.height() + 2 * coarse_pad_);
  padded_code_.assign(padded_cells, static_cast<std::uint8_t>(kCodeInside));
  padded_drivable_.assign(padded_cells, 0);
  for (int row = 0; row < field_.height(); ++row) {
    const std::size_t from = static_cast<std::size_t>(row) * field_.width();
    const std::size_t to =
        static_cast<std::size_t>(row + coarse_pad_) * padded_width_ + coarse_pad_;
    std::copy_n(coarse_code_.begin() + static_cast<std::ptrdiff_t>(from), field_.width(),
                padded_code_.begin() + static_cast<std::ptrdiff_t>(to));
    std::copy_n(coarse_drivable_.begin() + static_cast<std::ptrdiff_t>(from), field_.width(),
                padded_drivable_.begin() + static_cast<std::ptrdiff_t>(to));
  }
  particles_.reserve(capacity);
  scratch_.reserve(capacity);
  weights_scratch_.reserve(capacity);
  log_w_.reserve(capacity);
  indices_.reserve(capacity);
  kld_bins_.reserve(capacity);
  beam_p_.reserve(capacity * robot::kNumFrontSonars);
  beam_ok_.reserve(capacity * robot::kNumFrontSonars);
  ray_points_.reserve(static_cast<std::size_t>(robot::kNumFrontSonars * n_rays));
  ray_x_.reserve(ray_points_.capacity());
  ray_y_.reserve(ray_points_.capacity());
  ray_ux_.reserve(ray_points_.capacity());
  ray_uy_.reserve(ray_points_.capacity());
  heading_cos_.reserve(capacity);
  heading_sin_.reserve(capacity);
#if defined(__x86_64__)
  avx2_ = __builtin_cpu_supports("avx2") != 0;
  avx512_ = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#endif
  sweep_.reserve(kSweepCapacity);
  path_.reserve(kPathCapacity);
  const auto drop_checks = static_cast<std::size_t>(params_.path_drop_checks);
  path_poses_max_ = static_cast<std::size_t>(std::ceil(params_.path_window)) + 4;
  const std::size_t pose_capacity = path_poses_max_;
  if (params_.path_check) {
    // The launch copies into these (no allocation in update()); the check's own buffers grow on
    // its thread.
    path_in_.window.reserve(kPathCapacity);
    path_in_.poses.reserve(pose_capacity);
    path_in_.state.scores.reserve(drop_checks);
    path_out_.state.scores.reserve(drop_checks + 1);
    path_scratch_.mapped.reserve(kPathCapacity);
    path_scratch_.p.reserve(kPathCapacity);
    path_scratch_.ok.reserve(kPathCapacity);
    path_scratch_.through.reserve(kPathCapacity);
  }
  path_state_.scores.reserve(drop_checks);
  path_poses_.reserve(pose_capacity);
  last_used_stamp_.fill(-std::numeric_limits<double>::infinity());
  correction_ = initial_world;
  odom_ = Pose2{};
  odom_at_update_ = Pose2{};
  hist_count_ = 0;
  reset(initial_world, params_.init_std_x, params_.init_std_y, params_.init_std_theta);
}

ParticleFilter::~ParticleFilter() {
  path_job_.wait();  // before the members it reads go (path_job_ is the first, so goes last)
}

void ParticleFilter::reset(const Pose2& robot_world, double std_x, double std_y, double std_theta) {
  std::normal_distribution<double> nx(0.0, std::max(std_x, 1e-12));
  std::normal_distribution<double> ny(0.0, std::max(std_y, 1e-12));
  std::normal_distribution<double> nt(0.0, std::max(std_theta, 1e-12));
  const std::size_t n = static_cast<std::size_t>(params_.num_particles);
  particles_.resize(n);
  const double w = 1.0 / static_cast<double>(n);
  for (auto& p : particles_) {
    p.pose = {robot_world.x + nx(rng_), robot_world.y + ny(rng_),
              wrapAngle(robot_world.theta + nt(rng_))};
    p.weight = w;
  }
  odom_at_update_ = odom_;
  window_start_ = travel_;  // a belief given from outside: no path check before new evidence
  path_state_.wins = 0;
  path_state_.last_search_travel = -1e300;  // the first check on the new window searches
  path_state_.scores.clear();
  ++belief_epoch_;
  health_.w_slow = health_.w_fast = 0.0;  // the averages start again at the next update
  health_.ratio = 1.0;
  health_.injected_fraction = 0.0;
  computeEstimate();
  correction_ = geometry::compose(robot_world, geometry::inverse(odom_));
}

bool ParticleFilter::resetTo(const Pose2& robot_world, double std_x, double std_y,
                             double std_theta) {
  if (!validReset(robot_world, std_x, std_y, std_theta)) return false;
  reset(robot_world, std_x, std_y, std_theta);
  ++health_.resets;
  return true;
}

bool ParticleFilter::resetGlobal() {
  if (free_cells_.empty()) return false;
  const std::size_t n =
      std::min(capacity_,
               static_cast<std::size_t>(std::max(params_.global_particles, params_.num_particles)));
  particles_.resize(n);
  const double w = 1.0 / static_cast<double>(n);
  for (auto& p : particles_) {
    p.pose = randomFreePose();
    p.weight = w;
  }
  odom_at_update_ = odom_;
  health_.w_slow = health_.w_fast = 0.0;
  health_.ratio = 1.0;
  health_.injected_fraction = 1.0;
  ++health_.resets;
  ++belief_epoch_;
  computeEstimate();
  correction_ = geometry::compose(estimate_at_update_, geometry::inverse(odom_));
  return true;
}

Pose2 ParticleFilter::randomFreePose() {
  std::uniform_int_distribution<std::size_t> pick(0, free_cells_.size() - 1);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  std::uniform_real_distribution<double> heading(-geometry::kPi, geometry::kPi);
  double x = 0.0, y = 0.0;
  field_.cellCenter(free_cells_[pick(rng_)], x, y);
  const double r = field_.resolution();
  return {x + r * jitter(rng_), y + r * jitter(rng_), heading(rng_)};
}

Pose2 ParticleFilter::candidatePose() {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (u(rng_) < params_.recovery_local_fraction) {
    std::normal_distribution<double> n(0.0, 1.0);
    const Pose2& e = estimate_at_update_;
    for (int attempt = 0; attempt < 8; ++attempt) {
      const Pose2 q{e.x + params_.recovery_local_std * n(rng_),
                    e.y + params_.recovery_local_std * n(rng_),
                    wrapAngle(e.theta + params_.recovery_local_std_theta * n(rng_))};
      const int idx = field_.cellIndex(q.x, q.y);
      if (idx >= 0 && field_.isFreeAt(q.x, q.y) &&
          field_.distanceOfCell(idx) >= params_.recovery_clearance) {
        return q;
      }
    }
  }
  return randomFreePose();
}

Pose2 ParticleFilter::recoveryPose() {
  // Sensor resetting (Lenser and Veloso 2000): the most likely of a few random free poses
  // against this update's readings, so that a recovery particle starts where the sonars agree.
  Pose2 best = candidatePose();
  if (params_.recovery_candidates <= 1 || ray_points_.empty()) return best;
  double best_ll = pointsLogLikelihood(best, ray_points_);
  for (int k = 1; k < params_.recovery_candidates; ++k) {
    const Pose2 q = candidatePose();
    const double ll = pointsLogLikelihood(q, ray_points_);
    if (ll > best_ll) {
      best = q;
      best_ll = ll;
    }
  }
  return best;
}

std::size_t ParticleFilter::sampleParticles(ParticleSample* out, std::size_t capacity) const {
  const std::size_t n = particles_.size();
  const std::size_t m = std::min(n, capacity);
  for (std::size_t i = 0; i < m; ++i) {
    // Every k-th, spread over the whole set (k = n / m, not an integer in general).
    const Particle& p = particles_[i * n / m];
    out[i] = {p.pose.x, p.pose.y, p.pose.theta, p.weight};
  }
  return m;
}

void ParticleFilter::update(const Pose2& odom_pose, const SonarArray& sonar, double now_s) {
  // Odometry history for the time compensation of the sequentially fired sonars.
  hist_t_[hist_head_] = now_s;
  hist_pose_[hist_head_] = odom_pose;
  hist_head_ = (hist_head_ + 1) % kHistory;
  hist_count_ = std::min(hist_count_ + 1, kHistory);
  travel_ += std::hypot(odom_pose.x - odom_.x, odom_pose.y - odom_.y);
  odom_ = odom_pose;
  if (sweep_active_) {
    sweep_turned_ += std::abs(wrapAngle(odom_pose.theta - sweep_last_theta_));
    sweep_last_theta_ = odom_pose.theta;
  }
  // The path check launched last, at the update its delay after the launch (McLParams::
  // path_check_delay): a point of the inputs' sequence, so the result is the same whatever the
  // threads' timing. Before this update's own work (a relocalization re-initialises the set).
  if (path_in_flight_ && now_s >= path_apply_s_) finishPathCheck();

  const OdometryDelta delta = decomposeOdometry(odom_at_update_, odom_pose);
  const double dtheta = std::abs(wrapAngle(odom_pose.theta - odom_at_update_.theta));
  if (delta.trans < params_.update_min_d && dtheta < params_.update_min_a) return;

  moveParticles(delta);
  collectBeams(sonar, now_s);
  health_.injected_fraction = 0.0;
  if (!ray_points_.empty()) {
    weigh();
    updateTrend();
    // The estimate of the weighed set, before resampling (the recovery particles it brings
    // carry no evidence yet).
    computeEstimate(heading_cos_.data(), heading_sin_.data());
    const double recovery = recoveryFraction();
    if (spread_.n_eff < params_.resample_threshold * static_cast<double>(particles_.size()) ||
        recovery > 0.0) {
      resample(recovery);
    }
  } else {
    computeEstimate();
  }
  odom_at_update_ = odom_pose;
  correction_ = geometry::compose(estimate_at_update_, geometry::inverse(odom_pose));
  ++filter_updates_;
  if (sweep_active_ && sweep_turned_ >= params_.sweep_turn) {
    finishSweep();
  } else if (params_.path_check && !sweep_active_ &&
             travel_ - last_check_travel_ >= params_.path_check_every &&
             travel_ - window_start_ >= params_.path_min_window) {
    // The next check due before the last one's result (a short delay or check spacing): that
    // one applied first, here.
    if (path_in_flight_) finishPathCheck();
    checkPath(now_s);
  }
}

// Flattened: the normal draws inline (GCC left Boost's ziggurat a call a draw, a third of the
// draws' instructions in its entry and exit).
[[gnu::flatten]] void ParticleFilter::moveParticles(const OdometryDelta& delta) {
  // sampleMotionOdometry with the terms' deviations computed once.
  const MotionStd sd = motionStd(delta, params_.motion);
  for (auto& p : particles_) {
    const double n1 = sd.rot1 > 0.0 ? normal_(rng_) : 0.0;
    const double n2 = sd.trans > 0.0 ? normal_(rng_) : 0.0;
    const double n3 = sd.rot2 > 0.0 ? normal_(rng_) : 0.0;
    p.pose = applyMotion(p.pose, delta, sd, n1, n2, n3);
  }
}

Pose2 ParticleFilter::odomAt(double t) const {
  // Newest first.
  Pose2 newer = hist_pose_[(hist_head_ + kHistory - 1) % kHistory];
  double t_newer = hist_t_[(hist_head_ + kHistory - 1) % kHistory];
  if (t >= t_newer) return newer;
  for (std::size_t k = 2; k <= hist_count_; ++k) {
    const std::size_t i = (hist_head_ + kHistory - k) % kHistory;
    const double t_older = hist_t_[i];
    const Pose2& older = hist_pose_[i];
    if (t >= t_older) {
      const double span = t_newer - t_older;
      const double a = span > 0.0 ? (t - t_older) / span : 0.0;
      return {older.x + a * (newer.x - older.x), older.y + a * (newer.y - older.y),
              wrapAngle(older.theta + a * wrapAngle(newer.theta - older.theta))};
    }
    newer = older;
    t_newer = t_older;
  }
  return newer;  // older than the history: its oldest pose
}

void ParticleFilter::collectBeams(const SonarArray& sonar, double now_s) {
  ray_points_.clear();
  // Candidate sonars: new, recent, in range.
  std::array<int, robot::kNumFrontSonars> candidates{};
  int n_candidates = 0;
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const robot::SonarReading& s = sonar[static_cast<std::size_t>(i)];
    if (s.stamp_s < 0.0 || !(s.stamp_s > last_used_stamp_[static_cast<std::size_t>(i)])) continue;
    if (now_s - s.stamp_s > params_.max_reading_age) continue;
    last_used_stamp_[static_cast<std::size_t>(i)] = s.stamp_s;
    if (!(s.range_m >= params_.min_range) || s.range_m >= params_.max_usable_range) continue;
    candidates[static_cast<std::size_t>(n_candidates++)] = i;
  }
  if (sweep_active_) {  // every reading of the turn, in the odometry frame
    for (int ci = 0; ci < n_candidates && sweep_.size() < kSweepCapacity; ++ci) {
      const int i = candidates[static_cast<std::size_t>(ci)];
      const robot::SonarReading& s = sonar[static_cast<std::size_t>(i)];
      sweep_.push_back({geometry::compose(odomAt(s.stamp_s),
                                          robot::kFrontSonarMounts[static_cast<std::size_t>(i)]),
                        s.range_m, travel_});
    }
  }
  keepPathReadings(candidates.data(), n_candidates, sonar);
  const int n_beams = std::min(n_candidates, params_.max_beams);
  const std::size_t start = n_candidates > 0 ? beam_cursor_ % n_candidates : 0;
  if (n_beams < n_candidates) ++beam_cursor_;
  const double c0 = std::cos(odom_.theta);
  const double s0 = std::sin(odom_.theta);
  for (int b = 0; b < n_beams; ++b) {
    // Evenly spread subsample of the candidates, rotating from update to update.
    const std::size_t ci =
        (start + static_cast<std::size_t>(b) * static_cast<std::size_t>(n_candidates) /
                     static_cast<std::size_t>(n_beams)) %
        static_cast<std::size_t>(n_candidates);
    const int i = candidates[ci];
    const robot::SonarReading& s = sonar[static_cast<std::size_t>(i)];
    // Robot pose when the sonar fired, in the current robot frame (from odometry).
    const Pose2 then = odomAt(s.stamp_s);
    const double dx = then.x - odom_.x;
    const double dy = then.y - odom_.y;
    const Pose2 rel{c0 * dx + s0 * dy, -s0 * dx + c0 * dy, wrapAngle(then.theta - odom_.theta)};
    const Pose2 sensor =
        geometry::compose(rel, robot::kFrontSonarMounts[static_cast<std::size_t>(i)]);
    const double cs = std::cos(sensor.theta);
    const double ss = std::sin(sensor.theta);
    for (std::size_t k = 0; k < cone_cos_.size(); ++k) {
      const double ux = cs * cone_cos_[k] - ss * cone_sin_[k];
      const double uy = ss * cone_cos_[k] + cs * cone_sin_[k];
      ray_points_.push_back(
          {sensor.x + s.range_m * ux, sensor.y + s.range_m * uy, ux, uy, s.range_m});
    }
  }
}

void ParticleFilter::endPointColumns(const RayPoint* points, std::size_t n, double* xs, double* ys,
                                     double* uxs, double* uys) {
  for (std::size_t k = 0; k < n; ++k) {
    xs[k] = points[k].x;
    ys[k] = points[k].y;
    uxs[k] = points[k].ux;
    uys[k] = points[k].uy;
  }
}

void ParticleFilter::endPointCells(const LikelihoodField::GridPose& g, const RayColumns& cols,
                                   std::size_t n, double* eus, double* evs, double* dus,
                                   double* dvs, int* idxs) const {
  const double* xs = cols.x;
  const double* ys = cols.y;
  const double* uxs = cols.ux;
  const double* uys = cols.uy;
  const double width = field_.width();
  const double height = field_.height();
  std::size_t k = 0;
#if defined(__x86_64__)
  if (avx512_) {
    k = endPointCellsAvx512(g, xs, ys, uxs, uys, n, width, height, eus, evs, dus, dvs, idxs);
  }
  if (avx2_) {
    k += endPointCellsAvx2(g, xs + k, ys + k, uxs + k, uys + k, n - k, width, height, eus + k,
                           evs + k, dus + k, dvs + k, idxs + k);
  }
#endif
  if (k == 0) {
    k = endPointCellsLanes<2>(g, xs, ys, uxs, uys, n, width, height, eus, evs, dus, dvs, idxs);
  }
  for (; k < n; ++k) {
    eus[k] = g.u0 + g.uu_x * xs[k] + g.uu_y * ys[k];
    evs[k] = g.v0 + g.vv_x * xs[k] + g.vv_y * ys[k];
    dus[k] = g.uu_x * uxs[k] + g.uu_y * uys[k];
    dvs[k] = g.vv_x * uxs[k] + g.vv_y * uys[k];
    idxs[k] = field_.indexAt(eus[k], evs[k]);
  }
}

std::size_t ParticleFilter::beamProbabilities(const Pose2& pose,
                                              const std::vector<RayPoint>& points,
                                              const RayColumns* cols, double* out_p,
                                              std::uint8_t* explained,
                                              std::uint8_t* went_through) const {
  double sin_theta = 0.0, cos_theta = 1.0;
  geometry::sinCos(pose.theta, sin_theta, cos_theta);
  return beamProbabilities(pose, cos_theta, sin_theta, points, cols, out_p, explained,
                           went_through);
}

std::size_t ParticleFilter::beamProbabilities(const Pose2& pose, double cos_theta, double sin_theta,
                                              const std::vector<RayPoint>& points,
                                              const RayColumns* cols, double* out_p,
                                              std::uint8_t* explained,
                                              std::uint8_t* went_through) const {
  // Everything in grid coordinates (cells; likelihood_field.hpp, GridPose and FieldCell): one
  // transform per particle, one record per end point.
  const LikelihoodField::GridPose g = field_.gridPose(pose.x, pose.y, cos_theta, sin_theta);
  // The default model (specular and through-wall terms on, a margin beyond a cell's half
  // diagonal) with its tests known to the compiler: fewer instructions a ray.
  const double margin_cells = params_.through_margin / field_.resolution();
  if (params_.specular_weight < 1.0 && params_.through_wall_weight < 1.0 &&
      margin_cells * margin_cells > 0.5) {
    return beamsAt<true>(g, points, cols, out_p, explained, went_through);
  }
  return beamsAt<false>(g, points, cols, out_p, explained, went_through);
}

template <bool kDefaultModel>
std::size_t ParticleFilter::beamsAt(const LikelihoodField::GridPose& g,
                                    const std::vector<RayPoint>& points, const RayColumns* cols,
                                    double* out_p, std::uint8_t* explained,
                                    std::uint8_t* went_through) const {
  const double inv_res = 1.0 / field_.resolution();
  const std::size_t rays = cone_cos_.size();
  const double p_rand = params_.z_rand / params_.sonar_max_range;
  const bool specular = kDefaultModel || params_.specular_weight < 1.0;
  const bool through = kDefaultModel || params_.through_wall_weight < 1.0;
  const double margin = params_.through_margin;            // m
  const double margin_cells = margin * inv_res;            // cells
  const double margin2 = margin_cells * margin_cells;      // cells^2
  const bool self_short = kDefaultModel || margin2 > 0.5;  // beyond a cell's half diagonal
  // A ray direction below has length inv_res (cells per metre).
  const double min_cos = cos_max_incidence_ * inv_res;
  const double explained_min = explained_hit_ * params_.field.unknown_weight;
  std::size_t n_beams = 0;
  // The end points' grid positions and cells for a chunk of whole beams at a time, two a vector
  // (SSE2, the same arithmetic as LikelihoodField::indexAt, so the same cells), without
  // branches; the look-ups below then overlap. Outside the map: -1.
  constexpr std::size_t kChunk = robot::kNumFrontSonars * kMaxConeRays;
  std::array<double, kChunk> eus, evs, dus, dvs;  // written for k < chunk before being read
  std::array<int, kChunk> idxs;
  std::size_t chunk = 0;
  std::size_t chunk_start = 0;
  // The count in a local: the stores below could alias the vector as far as the compiler knows
  // (it reloaded and divided its size every beam).
  const std::size_t n_points = points.size();
  for (std::size_t b = 0; b + rays <= n_points; b += rays) {
    if (b >= chunk_start + chunk) {
      chunk_start = b;
      chunk = std::min((n_points - b) / rays, kChunk / rays) * rays;
      RayColumns here;
      // Without columns: this chunk's, written first.
      std::array<double, kChunk> x_here, y_here, ux_here, uy_here;
      if (cols != nullptr) {
        here = {cols->x + b, cols->y + b, cols->ux + b, cols->uy + b};
      } else {
        endPointColumns(points.data() + b, chunk, x_here.data(), y_here.data(), ux_here.data(),
                        uy_here.data());
        here = {x_here.data(), y_here.data(), ux_here.data(), uy_here.data()};
      }
      endPointCells(g, here, chunk, eus.data(), evs.data(), dus.data(), dvs.data(), idxs.data());
    }
    const std::size_t at = b - chunk_start;
    double best = 0.0;
    bool through_wall = false;
    for (std::size_t j = 0; j < rays; ++j) {
      const int idx = idxs[at + j];
      if (idx < 0) continue;
      const FieldCell& cell = field_.cell(idx);
      // Deep inside a wall: the ray went through its surface. Walls only: unknown space may be
      // open in the world (an unexplored room), and a cone's side rays end deep behind a wall
      // the axis meets obliquely (the side test below weighs those by incidence).
      if (through && cell.state == LikelihoodField::kOccupiedCell && cell.dist > margin) {
        through_wall = true;
      }
      // No reflector within max_dist: hit 0 (LikelihoodField: both from dist >= max_dist), no
      // side tests (they need a wall): nothing more to add.
      if (cell.has_wall == 0) continue;
      const double h = cell.hit;
      if (!specular && !through) {
        best = std::max(best, h);
        continue;
      }
      // The side tests below measure from the nearest reflector cell's centre: in a reflector
      // cell, itself, less than half a diagonal away, so that they fail when the margin exceeds
      // that (through_margin 0.1 m = 2 cells): not computed.
      const bool side_test = through && (cell.reflector == 0 || !self_short);
      if (cell.has_normal == 0) {  // a corner or clutter: echoes from anywhere
        best = std::max(best, h);
        if (side_test && !through_wall) {
          // Behind it as seen from the sensor: the ray went past (through) it.
          const double range = points[b + j].range;
          const double du = dus[at + j], dv = dvs[at + j];  // the ray's direction, cells / m
          const double eu_w = eus[at + j] - cell.wall_u, ev_w = evs[at + j] - cell.wall_v;
          const double su_w = eu_w - du * range, sv_w = ev_w - dv * range;
          through_wall = eu_w * su_w + ev_w * sv_w < 0.0 && eu_w * eu_w + ev_w * ev_w > margin2;
        }
        continue;
      }
      const double nu = cell.normal_u, nv = cell.normal_v;
      const double du = dus[at + j], dv = dvs[at + j];  // the ray's direction, cells / m
      const double incidence = nu * du + nv * dv;
      const bool echoes = std::abs(incidence) >= min_cos;
      best = std::max(best, specular && !echoes ? h * params_.specular_weight : h);
      if (echoes && side_test && !through_wall) {
        // The sensor and the end point on opposite sides of an echoing wall.
        const double side_end = nu * (eus[at + j] - cell.wall_u) + nv * (evs[at + j] - cell.wall_v);
        const double side_sensor = side_end - points[b + j].range * incidence;
        through_wall = side_end * side_sensor < 0.0 && std::abs(side_end) > margin_cells;
      }
    }
    double p = params_.z_hit * best;
    if (through_wall) p *= params_.through_wall_weight;
    out_p[n_beams] = p + p_rand;
    // An unknown reflector scores unknown_weight at best: the threshold scales with it.
    explained[n_beams] = !through_wall && best >= explained_min;
    if (went_through != nullptr) went_through[n_beams] = through_wall ? 1 : 0;
    ++n_beams;
  }
  return n_beams;
}

double ParticleFilter::combine(const Pose2& pose, const double* p, std::size_t n_beams,
                               const std::uint8_t* skip) const {
  // One log per 16 beams rather than one per beam (each p >= z_rand / range: no underflow).
  double ll = 0.0;
  double product = 1.0;
  std::size_t in_product = 0;
  for (std::size_t b = 0; b < n_beams; ++b) {
    if (skip != nullptr && skip[b] != 0) continue;
    product *= p[b];
    if (++in_product == 16) {
      ll += std::log(product);
      product = 1.0;
      in_product = 0;
    }
  }
  ll += std::log(product);
  ll *= params_.beam_exponent;
  if (!field_.isFreeAt(pose.x, pose.y)) ll += std::log(params_.non_free_weight);
  return ll;
}

double ParticleFilter::pointsLogLikelihood(const Pose2& pose,
                                           const std::vector<RayPoint>& points) const {
  std::array<double, robot::kNumFrontSonars> p{};
  std::array<std::uint8_t, robot::kNumFrontSonars> ok{};
  std::vector<double> pv;
  std::vector<std::uint8_t> okv;
  const std::size_t rays = cone_cos_.size();
  const std::size_t beams = points.size() / rays;
  double* pp = p.data();
  std::uint8_t* po = ok.data();
  if (beams > p.size()) {  // logLikelihood() may get more beams than a sonar ring has
    pv.resize(beams);
    okv.resize(beams);
    pp = pv.data();
    po = okv.data();
  }
  const std::size_t n = beamProbabilities(pose, points, nullptr, pp, po);
  return combine(pose, pp, n, nullptr);
}

double ParticleFilter::logLikelihood(const Pose2& pose, const std::vector<Beam>& beams) const {
  // Same maths as the filter's hot path, on explicit beams.
  std::vector<RayPoint> points;
  for (const Beam& beam : beams) {
    const double cs = std::cos(beam.sensor_robot.theta);
    const double ss = std::sin(beam.sensor_robot.theta);
    for (std::size_t k = 0; k < cone_cos_.size(); ++k) {
      const double ux = cs * cone_cos_[k] - ss * cone_sin_[k];
      const double uy = ss * cone_cos_[k] + cs * cone_sin_[k];
      points.push_back({beam.sensor_robot.x + beam.range * ux,
                        beam.sensor_robot.y + beam.range * uy, ux, uy, beam.range});
    }
  }
  return pointsLogLikelihood(pose, points);
}

void ParticleFilter::weigh() {
  const std::size_t n = particles_.size();
  const std::size_t beams = ray_points_.size() / cone_cos_.size();
  log_w_.resize(n);
  beam_p_.resize(n * beams);
  beam_ok_.resize(n * beams);
  ray_x_.resize(ray_points_.size());
  ray_y_.resize(ray_points_.size());
  ray_ux_.resize(ray_points_.size());
  ray_uy_.resize(ray_points_.size());
  endPointColumns(ray_points_.data(), ray_points_.size(), ray_x_.data(), ray_y_.data(),
                  ray_ux_.data(), ray_uy_.data());
  const RayColumns cols{ray_x_.data(), ray_y_.data(), ray_ux_.data(), ray_uy_.data()};
  heading_cos_.resize(n);
  heading_sin_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    geometry::sinCos(particles_[i].pose.theta, heading_sin_[i], heading_cos_[i]);
    beamProbabilities(particles_[i].pose, heading_cos_[i], heading_sin_[i], ray_points_, &cols,
                      &beam_p_[i * beams], &beam_ok_[i * beams], nullptr);
  }
  // Health: the prior-weighted mean beam likelihood, every beam.
  {
    double like = 0.0, total_w = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (std::size_t b = 0; b < beams; ++b) sum += beam_p_[i * beams + b];
      like += particles_[i].weight * sum;
      total_w += particles_[i].weight;
    }
    health_.likelihood =
        total_w > 0.0 && beams > 0 ? like / (total_w * static_cast<double>(beams)) : 0.0;
  }
  // Beam skipping: the weight fraction of the particles that explain each beam.
  skip_.fill(0);
  if (params_.beam_skip && beams > 0) {
    std::array<double, robot::kNumFrontSonars> explained{};
    double total_w = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double w = particles_[i].weight;
      total_w += w;
      for (std::size_t b = 0; b < beams; ++b) {
        if (beam_ok_[i * beams + b]) explained[b] += w;
      }
    }
    std::size_t n_skip = 0;
    for (std::size_t b = 0; b < beams; ++b) {
      skip_[b] = explained[b] < params_.beam_skip_threshold * total_w ? 1 : 0;
      n_skip += skip_[b];
    }
    if (static_cast<double>(n_skip) >
        params_.beam_skip_error_threshold * static_cast<double>(beams)) {
      skip_.fill(0);
      n_skip = 0;
    }
    beams_skipped_ += n_skip;
  }
  beams_used_ += beams;
  double total = 0.0;
  if (params_.beam_exponent == 0.5 || params_.beam_exponent == 1.0) {
    // The posterior weight as a product, without a logarithm and an exponential per particle
    // (two thirds of weigh()'s time besides the beams): a sonar ring's at most 8 beam
    // probabilities, each >= z_rand / sonar_max_range, cannot underflow, and the weights were
    // normalised at the last update. Tempered by the square root at the default exponent.
    const bool root = params_.beam_exponent == 0.5;
    const double non_free = root ? std::sqrt(params_.non_free_weight) : params_.non_free_weight;
    for (std::size_t i = 0; i < n; ++i) {
      double product = 1.0;
      for (std::size_t b = 0; b < beams; ++b) {
        if (skip_[b] == 0) product *= beam_p_[i * beams + b];
      }
      const Pose2& pose = particles_[i].pose;
      double w = particles_[i].weight * (root ? std::sqrt(product) : product);
      if (!field_.isFreeAt(pose.x, pose.y)) w *= non_free;
      particles_[i].weight = w;
      total += w;
    }
  } else {
    double max_lw = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double prior = particles_[i].weight > 0.0 ? std::log(particles_[i].weight) : -1e300;
      log_w_[i] = prior + combine(particles_[i].pose, &beam_p_[i * beams], beams, skip_.data());
      max_lw = std::max(max_lw, log_w_[i]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      particles_[i].weight = std::exp(log_w_[i] - max_lw);
      total += particles_[i].weight;
    }
  }
  double sum_sq = 0.0;
  for (auto& p : particles_) {
    p.weight /= total;
    sum_sq += p.weight * p.weight;
  }
  spread_.n_eff = sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
  health_.n_eff_fraction = spread_.n_eff / static_cast<double>(n);
}

void ParticleFilter::updateTrend() {
  const double a_slow = params_.recovery_alpha_slow;
  const double a_fast = params_.recovery_alpha_fast;
  const double l = health_.likelihood;
  if (health_.w_slow <= 0.0) {
    health_.w_slow = health_.w_fast = l;  // first update since a reset
  } else {
    health_.w_slow += (a_slow > 0.0 ? a_slow : 0.001) * (l - health_.w_slow);
    health_.w_fast += (a_fast > 0.0 ? a_fast : 0.1) * (l - health_.w_fast);
  }
  health_.ratio = health_.w_slow > 0.0 ? health_.w_fast / health_.w_slow : 1.0;
}

double ParticleFilter::recoveryFraction() const {
  if (params_.recovery_alpha_slow <= 0.0 || free_cells_.empty()) return 0.0;
  double f = std::max(0.0, 1.0 - health_.ratio / params_.recovery_ratio);
  if (health_.confidence == Confidence::kLost) f = std::max(f, params_.lost_injection);
  return std::min(f, 1.0);
}

void ParticleFilter::resample(double recovery_fraction) {
  const std::size_t n = particles_.size();
  weights_scratch_.resize(n);
  for (std::size_t i = 0; i < n; ++i) weights_scratch_[i] = particles_[i].weight;
  std::size_t count = n;
  if (params_.kld) {
    count = static_cast<std::size_t>(params_.max_particles);
  } else if (n > static_cast<std::size_t>(params_.num_particles) &&
             health_.confidence == Confidence::kLocalized) {
    count = static_cast<std::size_t>(params_.num_particles);  // back from a global reset
  }
  lowVarianceResample(weights_scratch_, count, rng_, indices_);
  if (params_.kld) {
    // KLD-sampling (Fox 2003) over a systematic sample visited in random order: keep drawing
    // until the bound for the occupied (x, y, theta) bins is met.
    std::shuffle(indices_.begin(), indices_.end(), rng_);
    kld_bins_.clear();
    std::size_t needed = static_cast<std::size_t>(params_.min_particles);
    std::size_t m = 0;
    for (; m < indices_.size() && m < needed; ++m) {
      const Pose2& q = particles_[indices_[m]].pose;
      const auto bx = static_cast<std::int64_t>(std::floor(q.x / params_.kld_bin_xy));
      const auto by = static_cast<std::int64_t>(std::floor(q.y / params_.kld_bin_xy));
      const auto bt = static_cast<std::int64_t>(std::floor(q.theta / params_.kld_bin_theta));
      const std::uint64_t key = (static_cast<std::uint64_t>(bx & 0x1FFFFF) << 42) |
                                (static_cast<std::uint64_t>(by & 0x1FFFFF) << 21) |
                                static_cast<std::uint64_t>(bt & 0x1FFFFF);
      if (std::find(kld_bins_.begin(), kld_bins_.end(), key) == kld_bins_.end()) {
        kld_bins_.push_back(key);
        needed = std::max(needed, kldBound(kld_bins_.size(), params_.kld_epsilon, params_.kld_z));
      }
    }
    indices_.resize(m);
  }
  scratch_.resize(indices_.size());
  const double w = 1.0 / static_cast<double>(indices_.size());
  std::bernoulli_distribution replace(recovery_fraction);
  std::size_t injected = 0;
  double total = 0.0;
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    if (recovery_fraction > 0.0 && replace(rng_)) {
      scratch_[i].pose = recoveryPose();
      scratch_[i].weight = w * params_.recovery_weight;
      ++injected;
    } else {
      scratch_[i].pose = particles_[indices_[i]].pose;
      scratch_[i].weight = w;
    }
    total += scratch_[i].weight;
  }
  double sum_sq = 0.0;
  for (auto& p : scratch_) {
    p.weight /= total;
    sum_sq += p.weight * p.weight;
  }
  particles_.swap(scratch_);
  health_.injected += injected;
  health_.injected_fraction = static_cast<double>(injected) /
                              static_cast<double>(std::max<std::size_t>(1, indices_.size()));
  spread_.n_eff = sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
  spread_.particles = static_cast<int>(particles_.size());
  ++resamplings_;
}

bool ParticleFilter::SetSums::within(double cx, double cy, double r2) const {
  // A NaN position (which min and max pass over) makes its sum NaN: the loops decide then.
  if (!(std::isfinite(sx) && std::isfinite(sy))) return false;
  const double ax = min_x - cx, bx = max_x - cx, ay = min_y - cy, by = max_y - cy;
  return std::max(ax * ax, bx * bx) + std::max(ay * ay, by * by) <= r2;
}

double ParticleFilter::clusterAround(double& cx, double& cy, const SetSums& set) const {
  const double r2 = params_.cluster_radius * params_.cluster_radius;
  double sw = 0.0;
  for (int iteration = 0; iteration < 3; ++iteration) {  // mean shift, flat kernel
    double sx = 0.0, sy = 0.0;
    if (set.within(cx, cy, r2)) {  // all inside (a tracked set): the same sums as the loop's
      sx = set.sx;
      sy = set.sy;
      sw = set.sw;
    } else {
      sw = 0.0;
      for (const auto& p : particles_) {
        const double dx = p.pose.x - cx, dy = p.pose.y - cy;
        if (dx * dx + dy * dy > r2) continue;
        sx += p.weight * p.pose.x;
        sy += p.weight * p.pose.y;
        sw += p.weight;
      }
    }
    if (!(sw > 0.0)) return 0.0;
    cx = sx / sw;
    cy = sy / sw;
  }
  return sw;
}

void ParticleFilter::computeEstimate(const double* cos_theta, const double* sin_theta) {
  double total = 0.0, sum_sq = 0.0;
  const Particle* heaviest = nullptr;
  SetSums set{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
              std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : particles_) {
    total += p.weight;
    sum_sq += p.weight * p.weight;
    if (heaviest == nullptr || p.weight > heaviest->weight) heaviest = &p;
    set.min_x = std::min(set.min_x, p.pose.x);
    set.max_x = std::max(set.max_x, p.pose.x);
    set.min_y = std::min(set.min_y, p.pose.y);
    set.max_y = std::max(set.max_y, p.pose.y);
    set.sx += p.weight * p.pose.x;
    set.sy += p.weight * p.pose.y;
  }
  set.sw = total;
  if (!(total > 0.0) || heaviest == nullptr) return;
  // The heavier of the clusters around the heaviest particle and around the last estimate (a
  // tie keeps the last estimate).
  double ax = heaviest->pose.x, ay = heaviest->pose.y;
  const double wa = clusterAround(ax, ay, set);
  double bx = estimate_at_update_.x, by = estimate_at_update_.y;
  const double wb = clusterAround(bx, by, set);
  const bool first = wa > params_.cluster_switch * wb;
  const double cx = first ? ax : bx, cy = first ? ay : by;
  const double r2 = params_.cluster_radius * params_.cluster_radius;
  const bool all = set.within(cx, cy, r2);
  const auto inside = [&](const Particle& p) {
    const double dx = p.pose.x - cx, dy = p.pose.y - cy;
    return all || dx * dx + dy * dy <= r2;
  };
  double sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0, sw = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Particle& p = particles_[i];
    if (!inside(p)) continue;
    sx += p.weight * p.pose.x;
    sy += p.weight * p.pose.y;
    double s = 0.0, c = 1.0;
    if (cos_theta != nullptr && sin_theta != nullptr) {
      c = cos_theta[i];
      s = sin_theta[i];
    } else {
      geometry::sinCos(p.pose.theta, s, c);
    }
    sc += p.weight * c;
    ss += p.weight * s;
    sw += p.weight;
  }
  if (!(sw > 0.0)) return;
  const Pose2 mean{sx / sw, sy / sw, std::atan2(ss, sc)};
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : particles_) {
    if (!inside(p)) continue;
    const Eigen::Vector3d d(p.pose.x - mean.x, p.pose.y - mean.y,
                            wrapAngle(p.pose.theta - mean.theta));
    cov += (p.weight / sw) * d * d.transpose();
  }
  estimate_at_update_ = mean;
  spread_.covariance = cov;
  spread_.std_x = std::sqrt(cov(0, 0));
  spread_.std_y = std::sqrt(cov(1, 1));
  spread_.std_theta = std::sqrt(cov(2, 2));
  const double a = cov(0, 0), b = cov(0, 1), d = cov(1, 1);
  const double l_max = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  spread_.position_radius = std::sqrt(std::max(l_max, 0.0));
  spread_.particles = static_cast<int>(particles_.size());
  spread_.n_eff = sum_sq > 0.0 ? total * total / sum_sq : 0.0;
  health_.cluster_weight = sw / total;
  health_.confidence = assessConfidence(spread_.position_radius, health_.cluster_weight,
                                        health_.ratio, params_.confidence);
}

}  // namespace p3dx::localization
