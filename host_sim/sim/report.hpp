// What a run writes: result.json (the run's outcome) and log.csv (one row per Cartesian cycle).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/gcmsc/gcmsc.hpp"

namespace gcmsc::sim {

struct RunResult;

/// "bus_off+encoder_stale"-style names of a can::FaultSet::bits value ("" for 0).
std::string canFaultNames(std::uint32_t bits);

/// result.json text of a run of task `task_name` in scene `env`.
std::string resultJson(const std::string& task_name, const std::string& env, const RunResult& r,
                       double period_s);

/// Writes json to dir/result.json (nothing when dir is "").
void writeResult(const std::string& dir, const std::string& json);

/// One Cartesian cycle as log.csv shows it.
struct CycleRow {
  double t = 0.0;  ///< primitive time [s]
  const GcmscOutputs* out = nullptr;
  Transform tn_meas;                    ///< TN at the measured joints
  JointVec<6> q;                        ///< measured joints [rad]
  double env = 0.0;                     ///< the environment's coordinate
  const GcmscStatus* status = nullptr;  ///< for the field's columns
};

/// log.csv: the header before the first primitive's first row, then one row per Cartesian
/// cycle. The force_d* and *_rot columns are relative to the primitive's first cycle. With the
/// virtual force field on or monitored in the first primitive, five more columns: obstacle_mm
/// (the tool's nearest distance to an obstacle), field_vx, field_vy, field_vz (the field's push
/// in BASE, mm/s) and field_speed (its magnitude).
class CsvLog {
 public:
  CsvLog() = default;
  ~CsvLog() { close(); }
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  /// Opens dir/log.csv for writing (no log when it cannot be opened).
  void open(const std::string& dir);
  void close();
  /// A primitive with these frames starts: its first row sets the reference frames.
  /// field: the primitive runs or monitors the virtual force field.
  void beginPrimitive(const Transform& tr_nom, const Transform& tr_force, bool field = false);
  /// Records a cycle (the reference frames also when no file is open).
  void row(const CycleRow& r);

 private:
  std::FILE* f_ = nullptr;
  bool header_ = false;
  bool first_ = true;
  bool field_ = false;  ///< the header has the field's columns
  Transform tr_nom_ = Transform::Identity(), tr_force_ = Transform::Identity();
  Transform force0_ = Transform::Identity(), nom0_ = Transform::Identity();
};

}  // namespace gcmsc::sim
