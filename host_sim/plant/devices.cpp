#include "host_sim/plant/devices.hpp"

#include <algorithm>
#include <cmath>

namespace gcmsc::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586476925;
}

bool FtSensorModel::update(double t, const Vec6& truth) {
  // A small tolerance keeps a 1 ms sensor in step with a 1 ms plant despite rounding of t.
  if (has_sample_ && t < sample_time_ + spec_.sample_period_s - 1e-9) return false;
  saturated_ = false;
  for (int i = 0; i < 6; ++i) {
    double v = spec_.gain(i) * truth(i) + spec_.bias(i) + spec_.noise_std(i) * unit_(rng_);
    if (std::abs(v) > spec_.range(i)) {
      v = std::copysign(spec_.range(i), v);
      saturated_ = true;
    }
    reading_(i) = v;
  }
  sample_time_ = t;
  has_sample_ = true;
  return true;
}

std::int64_t EncoderModel::counts(double q) const {
  return static_cast<std::int64_t>(
      std::floor(q * spec_.gear * spec_.counts_per_motor_rev / kTwoPi));
}

double EncoderModel::angle(std::int64_t c) const {
  return static_cast<double>(c) * kTwoPi / (spec_.counts_per_motor_rev * spec_.gear);
}

double EncoderModel::resolution() const {
  return kTwoPi / (spec_.counts_per_motor_rev * std::abs(spec_.gear));
}

double AmplifierModel::step(double u, double dt) {
  const double lim = spec_.torque_limit;
  saturated_ = std::abs(u) > lim;
  const double uc = std::clamp(u, -lim, lim);
  const double tau = 1.0 / (kTwoPi * spec_.bandwidth_hz);
  y_ += (1.0 - std::exp(-dt / tau)) * (uc - y_);
  return y_;
}

}  // namespace gcmsc::sim
