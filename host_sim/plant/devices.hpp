// Device models of the simulated arm: what the real devices produce, with their imperfections.
// Each is a small value type stepped by the plant; none touches MuJoCo.
//
//  FtSensorModel    wrist force-torque sensor: bias, white noise, saturation, sample-and-hold at
//                   its own rate (so a sample has an age).
//  EncoderModel     incremental joint encoder on the motor shaft: counts per motor revolution,
//                   gear ratio, truncation to whole counts.
//  AmplifierModel   current-mode amplifier + motor: first-order current loop of a given
//                   bandwidth, saturation at the drive's peak torque (joint side).
#pragma once

#include <cstdint>
#include <random>

#include "core/eigen.hpp"

namespace gcmsc::sim {

struct FtSensorSpec {
  Vec6 bias = Vec6::Zero();          ///< constant offset of every sample [N, N m]
  Vec6 gain = Vec6::Ones();          ///< scale of the true wrench in a sample (calibration)
  Vec6 noise_std = Vec6::Zero();     ///< standard deviation of white noise [N, N m]
  Vec6 range = Vec6::Constant(1e9);  ///< saturation: |reading| clipped here [N, N m]
  double sample_period_s = 0.001;    ///< the sensor's own sample interval [s]
  std::uint32_t seed = 1;            ///< noise seed (runs are reproducible)
};

class FtSensorModel {
 public:
  explicit FtSensorModel(const FtSensorSpec& spec) : spec_(spec), rng_(spec.seed) {}
  /// Offers the true wrench at simulated time t [s]; samples it when the sensor's period has
  /// elapsed since its last sample. Returns true if a new sample was taken.
  bool update(double t, const Vec6& truth);
  const Vec6& reading() const { return reading_; }
  double sampleTime() const { return sample_time_; }
  bool saturated() const { return saturated_; }
  bool hasSample() const { return has_sample_; }
  const FtSensorSpec& spec() const { return spec_; }

 private:
  FtSensorSpec spec_;
  std::mt19937 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  Vec6 reading_ = Vec6::Zero();
  double sample_time_ = -1.0;
  bool saturated_ = false;
  bool has_sample_ = false;
};

struct EncoderSpec {
  double counts_per_motor_rev = 1000.0;  ///< after quadrature
  double gear = 1.0;                     ///< motor angle / joint angle (sign: direction)
};

class EncoderModel {
 public:
  EncoderModel() = default;
  explicit EncoderModel(const EncoderSpec& s) : spec_(s) {}
  /// Counts for joint angle q [rad] (truncated toward minus infinity, as a counter does).
  std::int64_t counts(double q) const;
  /// Joint angle [rad] that a count value stands for.
  double angle(std::int64_t counts) const;
  /// The angle the controller reads for true angle q.
  double measure(double q) const { return angle(counts(q)); }
  /// One count at the joint [rad].
  double resolution() const;

 private:
  EncoderSpec spec_;
};

struct AmplifierSpec {
  double bandwidth_hz = 500.0;  ///< current-loop -3 dB bandwidth
  double torque_limit = 1e9;    ///< peak joint-side torque [N m]
};

class AmplifierModel {
 public:
  AmplifierModel() = default;
  explicit AmplifierModel(const AmplifierSpec& s) : spec_(s) {}
  /// Advances by dt [s] with command u [N m]; returns the torque delivered [N m].
  double step(double u, double dt);
  double output() const { return y_; }
  bool saturated() const { return saturated_; }
  void reset(double y = 0.0) { y_ = y; }

 private:
  AmplifierSpec spec_;
  double y_ = 0.0;
  bool saturated_ = false;
};

}  // namespace gcmsc::sim
