// 1-D profiles: cubic, quintic, LSPB, double-S. See include/pickplace/motion/profiles.hpp.
#include "pickplace/motion/profiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "motion/polynomial.hpp"

namespace pickplace {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using detail::polyDerivative;

bool finite(double x) {
  return std::isfinite(x);
}

Result<void> checkFinite(const char* what, std::initializer_list<double> values) {
  for (double v : values)
    if (!finite(v)) return fail(fmt::format("{}: every value must be finite, got {}", what, v));
  return {};
}

Result<void> checkLimits(const char* what, const ProfileLimits& l, bool need_v, bool need_a,
                         bool need_j) {
  const std::pair<const char*, double> all[] = {{"max_velocity", l.max_velocity},
                                                {"max_acceleration", l.max_acceleration},
                                                {"max_jerk", l.max_jerk}};
  const bool needed[] = {need_v, need_a, need_j};
  for (int k = 0; k < 3; ++k) {
    const double v = all[k].second;
    if (std::isnan(v) || v <= 0)
      return fail(fmt::format("{}: {} must be > 0, got {}", what, all[k].first, v));
    if (needed[k] && !finite(v))
      return fail(fmt::format("{}: {} must be finite", what, all[k].first));
  }
  return {};
}

bool within(const ProfilePeaks& p, const ProfileLimits& l, bool jerk) {
  constexpr double tol = 1 + 1e-12;
  return p.velocity <= l.max_velocity * tol && p.acceleration <= l.max_acceleration * tol &&
         (!jerk || p.jerk <= l.max_jerk * tol);
}

ProfileState polyState(const double* c, int n, double t) {
  std::array<double, 6> d1{}, d2{}, d3{};
  polyDerivative(c, n, d1.data());
  polyDerivative(d1.data(), n - 1, d2.data());
  polyDerivative(d2.data(), n - 2, d3.data());
  ProfileState s;
  s.position = detail::polyEval(c, n, t);
  s.velocity = detail::polyEval(d1.data(), n - 1, t);
  s.acceleration = detail::polyEval(d2.data(), n - 2, t);
  s.jerk = n >= 3 ? detail::polyEval(d3.data(), n - 3, t) : 0.0;
  return s;
}

ProfilePeaks polyPeaks(const double* c, int n, double T) {
  ProfilePeaks p;
  if (T <= 0) return p;
  std::array<double, 6> d1{}, d2{}, d3{};
  polyDerivative(c, n, d1.data());
  polyDerivative(d1.data(), n - 1, d2.data());
  polyDerivative(d2.data(), n - 2, d3.data());
  p.velocity = detail::polyMaxAbs(d1.data(), n - 1, 0, T);
  p.acceleration = detail::polyMaxAbs(d2.data(), n - 2, 0, T);
  p.jerk = n >= 3 ? detail::polyMaxAbs(d3.data(), n - 3, 0, T) : 0.0;
  return p;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string_view profileTypeName(ProfileType type) {
  switch (type) {
    case ProfileType::Cubic:
      return "cubic";
    case ProfileType::Quintic:
      return "quintic";
    case ProfileType::Lspb:
      return "lspb";
    case ProfileType::SCurve:
      return "scurve";
  }
  return "?";
}

Result<ProfileType> parseProfileType(std::string_view text) {
  if (text == "cubic") return ProfileType::Cubic;
  if (text == "quintic") return ProfileType::Quintic;
  if (text == "lspb" || text == "trapezoid") return ProfileType::Lspb;
  if (text == "scurve" || text == "s-curve") return ProfileType::SCurve;
  return fail(fmt::format("unknown profile '{}': expected cubic, quintic, lspb or scurve", text));
}

// --- cubic -----------------------------------------------------------------------------------

Result<CubicProfile> CubicProfile::create(double p0, double p1, double duration, double v0,
                                          double v1) {
  if (auto ok = checkFinite("cubic profile", {p0, p1, duration, v0, v1}); !ok)
    return tl::unexpected(ok.error());
  CubicProfile c;
  c.p0_ = p0, c.p1_ = p1, c.v0_ = v0, c.v1_ = v1;
  if (duration == 0 && p0 == p1 && v0 == 0 && v1 == 0) {
    c.c_ = {p0, 0, 0, 0};
    return c;
  }
  if (duration <= 0)
    return fail(fmt::format("cubic profile: duration must be > 0 s, got {} s", duration));
  const double T = duration, d = p1 - p0;
  c.duration_ = T;
  c.c_ = {p0, v0, (3 * d - (2 * v0 + v1) * T) / (T * T), (-2 * d + (v0 + v1) * T) / (T * T * T)};
  return c;
}

Result<CubicProfile> CubicProfile::minimumTime(double p0, double p1, const ProfileLimits& limits,
                                               double v0, double v1) {
  if (auto ok = checkFinite("cubic profile", {p0, p1, v0, v1}); !ok)
    return tl::unexpected(ok.error());
  if (auto ok = checkLimits("cubic profile", limits, false, true, false); !ok)
    return tl::unexpected(ok.error());
  const double h = std::abs(p1 - p0);
  if (std::abs(v0) > limits.max_velocity || std::abs(v1) > limits.max_velocity)
    return fail(
        fmt::format("cubic profile: a boundary velocity ({} or {}) exceeds the velocity limit {}",
                    v0, v1, limits.max_velocity));
  if (v0 == 0 && v1 == 0) {
    if (h == 0) return create(p0, p1, 0);
    const double T =
        std::max(1.5 * h / limits.max_velocity, std::sqrt(6 * h / limits.max_acceleration));
    return create(p0, p1, T);
  }
  const double lower =
      std::max(h / limits.max_velocity, std::abs(v1 - v0) / limits.max_acceleration);
  const double T = detail::smallestFeasibleDuration(lower, [&](double t) {
    auto c = create(p0, p1, t, v0, v1);
    return c && within(c->peaks(), limits, false);
  });
  if (!std::isfinite(T))
    return fail("cubic profile: no duration keeps these boundary velocities within the limits");
  return create(p0, p1, T, v0, v1);
}

ProfileState CubicProfile::at(double t) const {
  if (!(t > 0) && t != 0) return {p0_, 0, 0, 0};  // before the start (or NaN): hold
  if (t < 0) return {p0_, 0, 0, 0};
  if (t > duration_) return {p1_, 0, 0, 0};
  if (duration_ == 0) return {p1_, 0, 0, 0};
  ProfileState s = polyState(c_.data(), 3, t);
  if (t == 0) s.position = p0_;
  if (t == duration_) s.position = p1_;
  return s;
}

ProfilePeaks CubicProfile::peaks() const {
  return polyPeaks(c_.data(), 3, duration_);
}

// --- quintic ---------------------------------------------------------------------------------

Result<QuinticProfile> QuinticProfile::create(double p0, double p1, double duration, double v0,
                                              double v1, double a0, double a1) {
  if (auto ok = checkFinite("quintic profile", {p0, p1, duration, v0, v1, a0, a1}); !ok)
    return tl::unexpected(ok.error());
  QuinticProfile q;
  q.p0_ = p0, q.p1_ = p1, q.v0_ = v0, q.v1_ = v1, q.a0_ = a0, q.a1_ = a1;
  if (duration == 0 && p0 == p1 && v0 == 0 && v1 == 0 && a0 == 0 && a1 == 0) {
    q.c_ = {p0, 0, 0, 0, 0, 0};
    return q;
  }
  if (duration <= 0)
    return fail(fmt::format("quintic profile: duration must be > 0 s, got {} s", duration));
  const double T = duration, d = p1 - p0, T2 = T * T, T3 = T2 * T;
  q.duration_ = T;
  q.c_ = {p0,
          v0,
          a0 / 2,
          (20 * d - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3),
          (-30 * d + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T3 * T),
          (12 * d - 6 * (v1 + v0) * T + (a1 - a0) * T2) / (2 * T3 * T2)};
  return q;
}

Result<QuinticProfile> QuinticProfile::minimumTime(double p0, double p1,
                                                   const ProfileLimits& limits, double v0,
                                                   double v1, double a0, double a1) {
  if (auto ok = checkFinite("quintic profile", {p0, p1, v0, v1, a0, a1}); !ok)
    return tl::unexpected(ok.error());
  if (auto ok = checkLimits("quintic profile", limits, false, false, false); !ok)
    return tl::unexpected(ok.error());
  if (!finite(limits.max_acceleration) && !finite(limits.max_jerk))
    return fail("quintic profile: max_acceleration or max_jerk must be finite");
  const double h = std::abs(p1 - p0);
  if (std::abs(v0) > limits.max_velocity || std::abs(v1) > limits.max_velocity)
    return fail(
        fmt::format("quintic profile: a boundary velocity ({} or {}) exceeds the velocity limit {}",
                    v0, v1, limits.max_velocity));
  if (std::abs(a0) > limits.max_acceleration || std::abs(a1) > limits.max_acceleration)
    return fail(fmt::format(
        "quintic profile: a boundary acceleration ({} or {}) exceeds the acceleration limit {}", a0,
        a1, limits.max_acceleration));
  if (v0 == 0 && v1 == 0 && a0 == 0 && a1 == 0) {
    if (h == 0) return create(p0, p1, 0);
    const double T = std::max({1.875 * h / limits.max_velocity,
                               std::sqrt(10 / std::sqrt(3.0) * h / limits.max_acceleration),
                               std::cbrt(60 * h / limits.max_jerk)});
    return create(p0, p1, T);
  }
  const double lower =
      std::max(h / limits.max_velocity, std::abs(v1 - v0) / limits.max_acceleration);
  const double T = detail::smallestFeasibleDuration(lower, [&](double t) {
    auto q = create(p0, p1, t, v0, v1, a0, a1);
    return q && within(q->peaks(), limits, true);
  });
  if (!std::isfinite(T))
    return fail("quintic profile: no duration keeps these boundary states within the limits");
  return create(p0, p1, T, v0, v1, a0, a1);
}

ProfileState QuinticProfile::at(double t) const {
  if (!(t >= 0)) return {p0_, 0, 0, 0};
  if (t > duration_ || duration_ == 0) return {p1_, 0, 0, 0};
  ProfileState s = polyState(c_.data(), 5, t);
  if (t == 0) s.position = p0_;
  if (t == duration_) s.position = p1_;
  return s;
}

ProfilePeaks QuinticProfile::peaks() const {
  return polyPeaks(c_.data(), 5, duration_);
}

// --- LSPB ------------------------------------------------------------------------------------

Result<LspbProfile> LspbProfile::withBlend(double p0, double p1, double duration, double blend) {
  if (auto ok = checkFinite("lspb profile", {p0, p1, duration, blend}); !ok)
    return tl::unexpected(ok.error());
  LspbProfile l;
  l.p0_ = p0, l.p1_ = p1;
  if (duration == 0 && p0 == p1) return l;
  if (duration <= 0)
    return fail(fmt::format("lspb profile: duration must be > 0 s, got {} s", duration));
  if (blend <= 0)
    return fail(fmt::format("lspb profile: blend time must be > 0 s, got {} s", blend));
  if (blend > 0.5 * duration * (1 + 1e-12))
    return fail(fmt::format(
        "lspb profile: blend time {} s is more than half the duration {} s: the acceleration "
        "and deceleration blends would overlap (at most {} s)",
        blend, duration, 0.5 * duration));
  l.duration_ = duration;
  l.blend_ = std::min(blend, 0.5 * duration);
  l.velocity_ = (p1 - p0) / (duration - l.blend_);
  l.accel_ = l.velocity_ / l.blend_;
  return l;
}

Result<LspbProfile> LspbProfile::minimumTime(double p0, double p1, const ProfileLimits& limits) {
  if (auto ok = checkFinite("lspb profile", {p0, p1}); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkLimits("lspb profile", limits, false, true, false); !ok)
    return tl::unexpected(ok.error());
  const double h = std::abs(p1 - p0), v = limits.max_velocity, a = limits.max_acceleration;
  if (h == 0) return withBlend(p0, p1, 0, 0);
  if (h >= v * v / a) {  // trapezoid: reaches the velocity limit
    const double tb = v / a;
    LspbProfile l;
    l.p0_ = p0, l.p1_ = p1;
    l.blend_ = tb;
    l.duration_ = h / v + tb;
    l.velocity_ = std::copysign(v, p1 - p0);
    l.accel_ = std::copysign(a, p1 - p0);
    return l;
  }
  const double tb = std::sqrt(h / a);  // triangle
  LspbProfile l;
  l.p0_ = p0, l.p1_ = p1;
  l.blend_ = tb;
  l.duration_ = 2 * tb;
  l.velocity_ = std::copysign(std::sqrt(h * a), p1 - p0);
  l.accel_ = std::copysign(a, p1 - p0);
  return l;
}

LspbProfile LspbProfile::timeScaled(double duration) const {
  if (duration_ == 0 || p0_ == p1_) {
    LspbProfile l = *this;
    l.duration_ = p0_ == p1_ ? duration : duration_;
    l.blend_ = kDefaultBlendFraction * l.duration_;
    l.velocity_ = l.accel_ = 0;
    return l;
  }
  const double k = duration_ / duration;
  LspbProfile l = *this;
  l.duration_ = duration;
  l.blend_ = blend_ / k;
  l.velocity_ = velocity_ * k;
  l.accel_ = accel_ * k * k;
  return l;
}

ProfileState LspbProfile::at(double t) const {
  if (!(t >= 0)) return {p0_, 0, 0, 0};
  if (t >= duration_) {
    if (t == duration_ && duration_ > 0) return {p1_, 0, -accel_, 0};
    return {p1_, 0, 0, 0};
  }
  if (t < blend_) return {p0_ + 0.5 * accel_ * t * t, accel_ * t, accel_, 0};
  const double w = duration_ - t;
  if (w < blend_) return {p1_ - 0.5 * accel_ * w * w, accel_ * w, -accel_, 0};
  return {p0_ + velocity_ * (t - 0.5 * blend_), velocity_, 0, 0};
}

ProfilePeaks LspbProfile::peaks() const {
  if (duration_ == 0 || p0_ == p1_) return {};
  return {std::abs(velocity_), std::abs(accel_), kInf};
}

// --- double S --------------------------------------------------------------------------------

Result<SCurveProfile> SCurveProfile::minimumTime(double p0, double p1,
                                                 const ProfileLimits& limits) {
  if (auto ok = checkFinite("scurve profile", {p0, p1}); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkLimits("scurve profile", limits, true, true, true); !ok)
    return tl::unexpected(ok.error());
  SCurveProfile s;
  s.p0_ = p0, s.p1_ = p1;
  s.sign_ = p1 >= p0 ? 1.0 : -1.0;
  const double h = std::abs(p1 - p0);
  if (h == 0) return s;
  const double vmax = limits.max_velocity, amax = limits.max_acceleration, jmax = limits.max_jerk;
  double tj = 0, ta = 0;
  if (vmax * jmax >= amax * amax) {
    tj = amax / jmax;
    ta = tj + vmax / amax;
  } else {
    tj = std::sqrt(vmax / jmax);
    ta = 2 * tj;
  }
  double tv = h / vmax - ta;
  if (tv <= 0) {
    tv = 0;
    if (h >= 2 * amax * amax * amax / (jmax * jmax)) {
      tj = amax / jmax;
      ta = 0.5 * tj + std::sqrt(0.25 * tj * tj + h / amax);
    } else {
      tj = std::cbrt(h / (2 * jmax));
      ta = 2 * tj;
    }
  }
  s.tj_ = tj, s.ta_ = ta, s.tv_ = tv, s.jmax_ = jmax;
  s.alim_ = jmax * tj;
  s.vlim_ = tv > 0 ? vmax : s.alim_ * (ta - tj);
  // With a cruise, re-derive the cruise time from the exact distance so the end is reached.
  if (tv > 0) s.tv_ = h / s.vlim_ - ta;
  s.base_duration_ = s.duration_ = 2 * ta + s.tv_;
  return s;
}

Result<SCurveProfile> SCurveProfile::withDuration(double p0, double p1, double duration,
                                                  const ProfileLimits& limits) {
  if (!finite(duration) || duration < 0)
    return fail(fmt::format("scurve profile: duration must be >= 0 s, got {} s", duration));
  auto s = minimumTime(p0, p1, limits);
  if (!s) return s;
  if (duration < s->duration() * (1 - 1e-12))
    return fail(fmt::format(
        "scurve profile: duration {} s is shorter than the minimum time {} s under the limits",
        duration, s->duration()));
  return s->timeScaled(std::max(duration, s->duration()));
}

SCurveProfile SCurveProfile::timeScaled(double duration) const {
  SCurveProfile s = *this;
  if (base_duration_ == 0) {
    s.duration_ = duration;
    s.scale_ = 1;
    return s;
  }
  s.duration_ = duration;
  s.scale_ = base_duration_ / duration;
  return s;
}

SCurveProfile SCurveProfile::withEnds(double p0, double p1) const {
  SCurveProfile s = *this;
  const double k = std::abs(p1 - p0) / std::abs(p1_ - p0_);
  s.p0_ = p0, s.p1_ = p1;
  s.sign_ = p1 >= p0 ? 1.0 : -1.0;
  s.jmax_ = jmax_ * k, s.alim_ = alim_ * k, s.vlim_ = vlim_ * k;
  return s;
}

ProfileState SCurveProfile::atUnscaled(double tau) const {
  // Acceleration half, from the start; the deceleration half mirrors it: s(t) = h - s(T - t).
  const double T = base_duration_, h = std::abs(p1_ - p0_);
  const bool mirrored = tau > ta_ + tv_;
  const double u = mirrored ? T - tau : tau;
  const double J = jmax_, A = alim_, V = vlim_, tj = tj_, ta = ta_;
  ProfileState s;
  if (u < tj) {
    s = {J * u * u * u / 6, J * u * u / 2, J * u, J};
  } else if (u < ta - tj) {
    const double w = u - tj;
    const double p1 = J * tj * tj * tj / 6, v1 = J * tj * tj / 2;
    s = {p1 + v1 * w + A * w * w / 2, v1 + A * w, A, 0};
  } else if (u <= ta) {
    const double w = ta - u;
    s = {V * ta / 2 - V * w + J * w * w * w / 6, V - J * w * w / 2, J * w, -J};
  } else {
    s = {V * ta / 2 + V * (u - ta), V, 0, 0};
  }
  if (mirrored) {
    s.position = h - s.position;
    s.acceleration = -s.acceleration;
  }
  return s;
}

ProfileState SCurveProfile::at(double t) const {
  if (!(t >= 0)) return {p0_, 0, 0, 0};
  if (t > duration_ || base_duration_ == 0) return {p1_, 0, 0, 0};
  const double k = scale_;
  ProfileState u = atUnscaled(t == duration_ ? base_duration_ : t * k);
  ProfileState s{p0_ + sign_ * u.position, sign_ * u.velocity * k, sign_ * u.acceleration * k * k,
                 sign_ * u.jerk * k * k * k};
  if (t == 0) s.position = p0_;
  if (t == duration_) s.position = p1_;
  return s;
}

ProfilePeaks SCurveProfile::peaks() const {
  if (base_duration_ == 0) return {};
  return {peakVelocity(), peakAcceleration(), jerk()};
}

// --- any -------------------------------------------------------------------------------------

double Profile::duration() const {
  return std::visit([](const auto& p) { return p.duration(); }, v_);
}
ProfileState Profile::at(double t) const {
  return std::visit([t](const auto& p) { return p.at(t); }, v_);
}
ProfilePeaks Profile::peaks() const {
  return std::visit([](const auto& p) { return p.peaks(); }, v_);
}
double Profile::startPosition() const {
  return std::visit([](const auto& p) { return p.startPosition(); }, v_);
}
double Profile::endPosition() const {
  return std::visit([](const auto& p) { return p.endPosition(); }, v_);
}
std::pair<double, double> Profile::positionRange() const {
  return std::visit(
      [](const auto& p) -> std::pair<double, double> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, JerkProfile>) {
          return p.positionRange();
        } else {
          double lo = std::min(p.startPosition(), p.endPosition());
          double hi = std::max(p.startPosition(), p.endPosition());
          if constexpr (std::is_same_v<P, CubicProfile> || std::is_same_v<P, QuinticProfile>) {
            // Polynomials with boundary velocities can pass their ends: check the velocity's
            // roots. (LSPB and the double S are monotonic.)
            constexpr int n = std::is_same_v<P, CubicProfile> ? 3 : 5;
            std::array<double, 6> d{};
            std::array<double, 8> roots{};
            detail::polyDerivative(p.coefficients().data(), n, d.data());
            const int k = detail::polyRoots(d.data(), n - 1, 0, p.duration(), roots.data());
            for (int i = 0; i < k; ++i) {
              const double q =
                  detail::polyEval(p.coefficients().data(), n, roots[static_cast<size_t>(i)]);
              lo = std::min(lo, q), hi = std::max(hi, q);
            }
          }
          return {lo, hi};
        }
      },
      v_);
}

}  // namespace pickplace
