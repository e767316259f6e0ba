// The uncertainty file of a Monte-Carlo prediction (gcmsc-umi simulate --samples N --uncertainty
// FILE): distributions over the remote's world that the nominal prediction takes as exact.
//
//   [uncertainty]
//   name = "door_default"
//   [scene.door_hinge_friction_nm]          # a [scene] key of a scene of the sequence, its unit
//   dist = "uniform"                        # uniform (min, max) | normal (mean, std)
//   min = 0.02                              #   | truncated_normal (mean, std, min, max)
//   max = 0.10
//   [sensor.force_bias_n]                   # wrist F/T sensor, drawn per axis: force_bias_n,
//   dist = "normal"                         #   torque_bias_nmm (added to the bias), force_noise_n,
//   mean = 0.0                              #   torque_noise_nmm (std of the white noise),
//   std = 0.5                               #   force_scale, torque_scale (gain, 1 = calibrated)
//   [operator.time_scale]                   # scripted operator: time_scale (factor on every
//   dist = "uniform"                        #   segment's times and the stop time: timing
//   min = 0.9                               #   jitter), amplitude_scale (factor on every
//   max = 1.1                               #   segment's motion)
//   [arm.payload_mass_kg]                   # the arm beyond its models (sim::ArmVariation):
//   dist = "uniform"                        #   payload_mass_kg (a mass rigid with the gripper
//   min = 0.0                               #   that no massProp knows), payload_com_mm (its
//   max = 1.0                               #   centre from the gripper's, SENSOR axes, per
//                                           #   axis), friction_scale (factor on a joint's dry
//                                           #   and viscous friction, per joint j1 .. j6)
//   [link.delay_s]                          # the link station <-> remote, both ways alike
//   dist = "uniform"                        #   (host_sim/linkemu, send's options): delay_s (one
//   min = 3.5                               #   way; the paper's 8 s round trip is 4), jitter_s,
//   max = 4.5                               #   loss, dup, reorder (probabilities),
//                                           #   reorder_hold_s, outage_start_s and
//                                           #   outage_length_s (station time) [s]
//
// A scene key is drawn for the first scene of the world that knows it (the one the arm first
// meets; a later scene of the same env keeps its own values). Units as in task files (mm, deg, N,
// N-mm, kg); scene keys in their own unit (host_sim/envs/*.md); link times in seconds as send's
// options. A link key makes every sample send the sequence over the drawn link (simulateUplink,
// predict.hpp): the link keys not drawn are those of a perfect link (0; reorder_hold_s 1 s,
// host_sim/linkemu's).
// Every error names file:line:column; a bad file runs nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host_sim/plant/devices.hpp"

namespace gcmsc::sim {
struct World;
}

namespace gcmsc::umi {

struct Sequence;
struct PredictOptions;

enum class Dist { kUniform, kNormal, kTruncatedNormal };

/// One declared distribution; a per-axis parameter stands for three variables (x, y, z), a
/// per-joint one for six (j1 .. j6).
struct UncertainParam {
  std::string cls;  ///< "scene", "sensor", "operator", "arm", "link"
  std::string key;  ///< e.g. door_hinge_friction_nm, force_bias_n, time_scale
  Dist dist = Dist::kUniform;
  double mean = 0, std = 0, min = 0, max = 0;
  int axes = 1;       ///< 3: per axis (x, y, z); 6: per joint
  std::string where;  ///< file:line:column of its table
};

struct Uncertainty {
  std::string file;
  std::string name;
  std::vector<UncertainParam> params;
  /// One name per drawn variable, in draw order: "scene.door_hinge_friction_nm",
  /// "sensor.force_bias_n.x", ...
  [[nodiscard]] std::vector<std::string> variables() const;
  /// The variables' values of the sample with this seed (a pure function of the seed).
  [[nodiscard]] std::vector<double> draw(std::uint64_t sample_seed) const;
  /// A link key is drawn: the samples run over the link (simulateUplink).
  [[nodiscard]] bool hasLink() const;
  /// Puts the drawn values into a prediction's options: the world's scene values and operator
  /// scripts (edit_world), the wrist sensor (ft) and its noise seed, the arm's payload and
  /// friction (arm), the link and its seeds (link, if hasLink()).
  void apply(const std::vector<double>& values, std::uint64_t sample_seed,
             PredictOptions& po) const;
  /// One-line description of each parameter ("scene.door_mass_kg: uniform 2 .. 4").
  [[nodiscard]] std::string describe() const;
};

struct UncertaintyLoad {
  Uncertainty u;
  std::vector<std::string> errors;  ///< "file:line:col: message"
  [[nodiscard]] bool ok() const { return errors.empty(); }
  [[nodiscard]] std::string errorText() const;
};

/// Loads and checks the file against the world the sequence runs in (world: the one
/// simulateMujoco builds): a scene key must be known by one of its scenes and every value a
/// distribution can draw must lie in that scene's range.
UncertaintyLoad loadUncertainty(const std::string& file, const sim::World& world);

/// The seed of sample k of a campaign seeded with s (splitmix64 of both).
std::uint64_t sampleSeed(std::uint64_t campaign_seed, std::uint64_t k);

}  // namespace gcmsc::umi
