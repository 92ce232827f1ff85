#include "selfsim/matching/dtw_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "selfsim/util/error.hpp"

namespace selfsim::matching {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kInfF = std::numeric_limits<float>::infinity();

// The trajectory at `n` instants evenly spread over its duration (linear interpolation).
Eigen::Matrix<double, 9, Eigen::Dynamic> resample(const std::vector<EffectorSample>& samples, std::size_t n) {
  Eigen::Matrix<double, 9, Eigen::Dynamic> out(9, static_cast<Eigen::Index>(n));
  const double t0 = samples.front().time, t1 = samples.back().time;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = n == 1 ? t0 : t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(n - 1);
    while (k + 1 < samples.size() && samples[k + 1].time < t) ++k;
    const auto& a = samples[k];
    const auto& b = samples[std::min(k + 1, samples.size() - 1)];
    const double span = b.time - a.time;
    const double w = span > 0.0 ? std::clamp((t - a.time) / span, 0.0, 1.0) : 0.0;
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      out.block<3, 1>(static_cast<Eigen::Index>(3 * e), static_cast<Eigen::Index>(i)) =
          (1.0 - w) * a.points[e] + w * b.points[e];
    }
  }
  return out;
}

// The largest x with x / n <= limit (n > 0): as x / n, rounded, never decreases with x,
// x / n > limit exactly when x > that. An infinite or undefined limit stands as it is.
double largest_within(double limit, double n) {
  if (!std::isfinite(limit)) return limit;
  double x = limit * n;
  while (x / n > limit) x = std::nextafter(x, -kInf);
  while (std::nextafter(x, kInf) / n <= limit) x = std::nextafter(x, kInf);
  return x;
}

}  // namespace

DtwMatcher::DtwMatcher(std::shared_ptr<const OwnMovements> movements, const MatcherOptions& options)
    : movements_(std::move(movements)), options_(options), keys_(*movements_), points_(options.template_points) {
  if (points_ < 3) throw Error("matcher dtw: template_points must be at least 3");
  if (!(options_.confidence > 0.5 && options_.confidence < 1.0))
    throw Error("matcher dtw: confidence must be in (0.5, 1)");
  if (!(options_.cost_scale > 0.0)) throw Error("matcher dtw: cost_scale must be > 0");
  if (!(options_.unknown_cost > 0.0)) throw Error("matcher dtw: unknown_cost must be > 0");
  if (!(options_.idle_weight >= 0.0 && options_.idle_weight <= 1.0))
    throw Error("matcher dtw: idle_weight must be in [0, 1]");
  if (!(options_.place_tolerance >= 0.0)) throw Error("matcher dtw: place_tolerance must be >= 0");
  if (!(options_.place_weight >= 0.0)) throw Error("matcher dtw: place_weight must be >= 0");
  stride_ = (points_ + 3) / 4 * 4;
  const std::size_t parts = movements_->parts().size();
  templates_.assign(parts * 9 * stride_, 0.0f);
  std::size_t p = 0;
  for (const auto& part : movements_->parts()) {
    auto t = resample(part.samples, points_);
    const Eigen::Matrix<double, 9, 1> start = t.col(0);
    t.colwise() -= start;
    // How much each effector moves in this model, relative to the one that moves most.
    Eigen::Vector3d extent;
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      const auto row = static_cast<Eigen::Index>(3 * e);
      extent[static_cast<Eigen::Index>(e)] = t.middleRows<3>(row).colwise().norm().maxCoeff();
      starts_.push_back(start.segment<3>(row));
      still_.push_back(t.middleRows<3>(row).isZero(0.0) ? 1 : 0);
    }
    const double most = extent.maxCoeff();
    Eigen::Vector3d w = Eigen::Vector3d::Ones();
    if (most > 0.0) w = (extent / most).cwiseMax(options_.idle_weight);
    for (std::size_t e = 0; e < kEffectorCount; ++e)
      weights_.push_back(static_cast<float>(w[static_cast<Eigen::Index>(e)]));
    float* out = &templates_[p * 9 * stride_];
    for (Eigen::Index r = 0; r < 9; ++r) {
      for (std::size_t j = 0; j < points_; ++j) {
        out[static_cast<std::size_t>(r) * stride_ + j] = static_cast<float>(t(r, static_cast<Eigen::Index>(j)));
      }
    }
    ++p;
  }
  column_.assign(parts * (stride_ + 2), kInfF);
  previous_ = column_;
  minimum_.assign(parts, kInf);
  initial_.assign(stride_, kInfF);
  initial_[0] = 0.0f;
  padding_.assign(stride_, kInfF);
  std::fill(padding_.begin(), padding_.begin() + static_cast<std::ptrdiff_t>(points_), 0.0f);
  begin(0.0);
}

void DtwMatcher::begin(double /*time*/) {
  alive_.assign(movements_->parts().size(), 1);
  best_part_ = keys_.first_part;
  key_score_.assign(keys_.count() + 1, kInf);
  posterior_.assign(keys_.count() + 1, 0.0);
  led_.assign(keys_.count() + 1, 0);
  fresh_ = false;
  have_origin_ = false;
  state_ = MatchState{};
}

void DtwMatcher::add(const EffectorSample& sample) {
  if (!have_origin_) {
    origin_ = sample;
    have_origin_ = true;
  }
  latest_ = sample;
  fresh_ = true;
}

void DtwMatcher::score(std::size_t first, MatchState& state, bool count) {
  std::fill(key_score_.begin(), key_score_.end(), kInf);
  const double n = static_cast<double>(std::max<std::size_t>(1, state.observations));
  for (std::size_t p = 0; p < alive_.size(); ++p) {
    if (!alive_[p]) continue;
    const float* d = &column_[p * (stride_ + 2) + 2];
    const double s = (first == 0 ? minimum_[p] : static_cast<double>(*std::min_element(d + first, d + points_))) / n;
    const std::size_t key = keys_.key_of_part[p];
    if (s < key_score_[key]) {
      key_score_[key] = s;
      best_part_[key] = p;
    }
  }
  key_score_.back() = options_.unknown_cost;
  const double best = *std::min_element(key_score_.begin(), key_score_.end());
  double total = 0.0;
  for (std::size_t k = 0; k < key_score_.size(); ++k) {
    posterior_[k] = std::isfinite(key_score_[k]) ? std::exp(-(key_score_[k] - best) / options_.cost_scale) : 0.0;
    total += posterior_[k];
  }
  for (auto& p : posterior_) p /= total;
  std::size_t leader = key_score_.size() - 1;
  double runner = 0.0;
  for (std::size_t k = 0; k < posterior_.size(); ++k) {
    if (posterior_[k] > posterior_[leader]) leader = k;
  }
  for (std::size_t k = 0; k < posterior_.size(); ++k) {
    if (k != leader) runner = std::max(runner, posterior_[k]);
  }
  if (count) ++led_[leader];
  state.votes = led_[leader];
  state.margin = posterior_[leader] - runner;
  state.score = posterior_[leader];
  if (leader == key_score_.size() - 1) {
    state.candidate.reset();
  } else {
    state.candidate = best_part_[leader];
  }
}

double DtwMatcher::advance(std::size_t p, bool first, const std::array<float, 3 * kEffectorCount>& shape_at) {
  const std::size_t at = p * (stride_ + 2) + 2;
  float* d = &column_[at];
  const float* before = &previous_[at];
  // Both cost terms measure a template point's displacement against a point: the chunk's
  // own displacement (shape), and the latest sample's offset from the template's first
  // point (place: the latest sample against the template point's position).
  const float* t = &templates_[p * 9 * stride_];
  std::array<float, 3 * kEffectorCount> place_at{};
  const float* weight = &weights_[p * kEffectorCount];
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    const Eigen::Vector3d place = latest_.points[e] - starts_[p * kEffectorCount + e];
    for (std::size_t k = 0; k < 3; ++k) place_at[3 * e + k] = static_cast<float>(place[static_cast<Eigen::Index>(k)]);
  }
  const auto tolerance = static_cast<float>(options_.place_tolerance);
  const auto place_weight = static_cast<float>(options_.place_weight);
  // Within the tolerance the place term is 0 (sqrt(x) <= t for x <= t * t, rounded), and
  // need not be taken; unless an infinite weight makes it undefined there.
  const bool skip = std::isfinite(place_weight);
  // An effector the template does not move costs the same at every point: once.
  const auto term_of = [&](float sx, float sy, float sz, float ox, float oy, float oz) {
    float term = std::sqrt(sx * sx + sy * sy + sz * sz);
    const float o2 = ox * ox + oy * oy + oz * oz;
    if (!skip || o2 > tolerance * tolerance) term += place_weight * std::max(std::sqrt(o2) - tolerance, 0.0f);
    return term;
  };
  const char* still = &still_[p * kEffectorCount];
  std::array<float, kEffectorCount> constant{};
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    if (still[e]) {
      constant[e] = weight[e] * term_of(shape_at[3 * e], shape_at[3 * e + 1], shape_at[3 * e + 2], place_at[3 * e],
                                        place_at[3 * e + 1], place_at[3 * e + 2]);
    }
  }
#if defined(__SSE2__)
  const __m128 inf = _mm_set1_ps(kInfF);
  const __m128 zero = _mm_setzero_ps(), tol = _mm_set1_ps(tolerance), tol2 = _mm_set1_ps(tolerance * tolerance),
               pw = _mm_set1_ps(place_weight);
  __m128 least = inf;
  // Every point is reached once the chunk has half as many samples (costs being finite).
  const bool reached = !first && 2 * (state_.observations - 1) + 1 >= points_;
  for (std::size_t j = 0; j < stride_; j += 4) {
    __m128 reach;
    if (first) {
      reach = _mm_loadu_ps(&initial_[j]);
    } else {
      const float* b = before + j;
      reach = _mm_min_ps(_mm_min_ps(_mm_loadu_ps(b), _mm_loadu_ps(b - 1)), _mm_loadu_ps(b - 2));
    }
    if (!reached && _mm_movemask_ps(_mm_cmplt_ps(reach, inf)) == 0) {
      _mm_storeu_ps(d + j, inf);
      continue;
    }
    __m128 sum = zero;
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      if (still[e]) {
        sum = _mm_add_ps(sum, _mm_set1_ps(constant[e]));
        continue;
      }
      const float* row = t + 3 * e * stride_ + j;
      const __m128 x = _mm_loadu_ps(row), y = _mm_loadu_ps(row + stride_), z = _mm_loadu_ps(row + 2 * stride_);
      const __m128 sx = _mm_sub_ps(_mm_set1_ps(shape_at[3 * e]), x);
      const __m128 sy = _mm_sub_ps(_mm_set1_ps(shape_at[3 * e + 1]), y);
      const __m128 sz = _mm_sub_ps(_mm_set1_ps(shape_at[3 * e + 2]), z);
      __m128 term = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(sx, sx), _mm_mul_ps(sy, sy)), _mm_mul_ps(sz, sz)));
      const __m128 ox = _mm_sub_ps(_mm_set1_ps(place_at[3 * e]), x);
      const __m128 oy = _mm_sub_ps(_mm_set1_ps(place_at[3 * e + 1]), y);
      const __m128 oz = _mm_sub_ps(_mm_set1_ps(place_at[3 * e + 2]), z);
      const __m128 o2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ox, ox), _mm_mul_ps(oy, oy)), _mm_mul_ps(oz, oz));
      if (!skip || _mm_movemask_ps(_mm_cmpgt_ps(o2, tol2)) != 0) {
        const __m128 off = _mm_sub_ps(_mm_sqrt_ps(o2), tol);
        term = _mm_add_ps(term, _mm_mul_ps(pw, _mm_max_ps(off, zero)));
      }
      sum = _mm_add_ps(sum, _mm_mul_ps(_mm_set1_ps(weight[e]), term));
    }
    __m128 next = _mm_add_ps(reach, sum);
    // Beyond the template's points: never reached.
    if (j + 4 > points_) next = _mm_add_ps(next, _mm_loadu_ps(&padding_[j]));
    _mm_storeu_ps(d + j, next);
    least = _mm_min_ps(least, next);
  }
  least = _mm_min_ps(least, _mm_movehl_ps(least, least));
  least = _mm_min_ss(least, _mm_shuffle_ps(least, least, 1));
  return static_cast<double>(_mm_cvtss_f32(least));
#else
  float least = kInfF;
  for (std::size_t j = 0; j < stride_; ++j) {
    const float reach = first ? initial_[j] : std::min(std::min(before[j], *(before + j - 1)), *(before + j - 2));
    if (!(reach < kInfF)) {
      d[j] = kInfF;
      continue;
    }
    float sum = 0.0f;
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      if (still[e]) {
        sum += constant[e];
        continue;
      }
      const float* row = t + 3 * e * stride_ + j;
      sum += weight[e] * term_of(shape_at[3 * e] - row[0], shape_at[3 * e + 1] - row[stride_],
                                 shape_at[3 * e + 2] - row[2 * stride_], place_at[3 * e] - row[0],
                                 place_at[3 * e + 1] - row[stride_], place_at[3 * e + 2] - row[2 * stride_]);
    }
    d[j] = reach + sum + padding_[j];
    least = std::min(least, d[j]);
  }
  return static_cast<double>(least);
#endif
}

MatchState DtwMatcher::observe(double time) {
  if (!fresh_) return state_;
  fresh_ = false;
  ++state_.observations;
  const bool first = state_.observations == 1;
  const double n = static_cast<double>(state_.observations);
  // Models the beam drops at this observation: worse than the best by more than `beam`.
  // One whose column cannot beat its last minimum (costs are never negative) and that is
  // already that far behind the best so far is dropped without its column.
  const bool pruning = state_.observations >= options_.min_dtw_observations;
  const bool early = pruning && !first && options_.beam >= 0.0;
  // Compared as column minima against the largest minimum within the beam (no division
  // per model): best_mean is the least minimum's mean, the division being monotonic.
  double best_least = kInf, best_mean = kInf, within = kInf;
  std::array<float, 3 * kEffectorCount> moved{};
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    for (std::size_t k = 0; k < 3; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      moved[3 * e + k] = static_cast<float>(latest_.points[e][i] - origin_.points[e][i]);
    }
  }
  std::swap(column_, previous_);
  const std::size_t count = alive_.size();
  const std::size_t start = leader_part_ < count ? leader_part_ : 0;
  std::size_t leader = start;
  for (std::size_t q = 0; q < count; ++q) {
    // The latest leader first, so that the best so far is good early.
    const std::size_t p = q == 0 ? start : (q <= start ? q - 1 : q);
    if (!alive_[p]) continue;
    if (early && minimum_[p] > within) {
      alive_[p] = 0;
      continue;
    }
    const double least = advance(p, first, moved);
    minimum_[p] = least;
    if (least < best_least) {
      best_least = least;
      best_mean = least / n;
      within = largest_within(best_mean + options_.beam, n);
      leader = p;
    }
  }
  leader_part_ = leader;
  if (pruning) {
    for (std::size_t p = 0; p < count; ++p) {
      if (alive_[p] && minimum_[p] > within) alive_[p] = 0;
    }
  }
  if (state_.decided) {
    state_.decided_now = false;
    return state_;
  }
  score(0, state_, true);
  if (state_.candidate && state_.observations >= options_.min_dtw_observations && state_.score >= options_.confidence) {
    state_.decided = state_.decided_now = true;
    state_.decided_at = time;
    state_.decision = state_.candidate;
  }
  return state_;
}

MatchState DtwMatcher::finish(double time) {
  if (state_.observations == 0) observe(time);
  // The verdict on the whole chunk: it must have reached its template's last fifth.
  score(points_ - std::max<std::size_t>(1, points_ / 5), state_, false);
  if (state_.observations < options_.min_dtw_observations) state_.candidate.reset();
  state_.conclude(time);
  return state_;
}

std::vector<std::pair<std::string, double>> DtwMatcher::scores() const {
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t k = 0; k < keys_.count(); ++k) {
    out.emplace_back(movements_->parts()[keys_.first_part[k]].movement, key_score_[k]);
  }
  out.emplace_back("none", options_.unknown_cost);
  return out;
}

}  // namespace selfsim::matching
