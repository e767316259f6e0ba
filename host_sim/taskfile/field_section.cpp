// [sensor.field] and its [[sensor.field.obstacle]] tables: the virtual force field
// (core/gcmsc/force_field.hpp), converted to SI (units.hpp) into Task::params.field.
#include <string>

#include "host_sim/taskfile/loader.hpp"
#include "host_sim/taskfile/units.hpp"

namespace gcmsc::taskfile::detail {

namespace {

using namespace units;

Vec3 mm3(const double* v) {
  return Vec3(mmToM(v[0]), mmToM(v[1]), mmToM(v[2]));
}

// One obstacle: shape, frame, then the keys its shape needs (any other key is unknown).
void readObstacle(Section& t, Obstacle& o) {
  (void)readEnum(t, "shape", Need::kRequired, o.shape);
  (void)readEnum(t, "frame", Need::kOptional, o.frame);
  double v[3];
  if (t.numbers("center_mm", Need::kRequired, 3, anyFinite("mm"), v)) o.center = mm3(v);
  if (o.shape == ObstacleShape::kSphere) {
    if (auto r = t.number("radius_mm", Need::kRequired, nonNegative("mm"))) o.radius = mmToM(*r);
  } else if (o.shape == ObstacleShape::kBox) {
    if (t.numbers("halfSize_mm", Need::kRequired, 3, nonNegative("mm"), v)) o.halfSize = mm3(v);
  } else if (t.numbers("normal", Need::kRequired, 3, anyFinite(""), v)) {
    o.normal = Vec3(v[0], v[1], v[2]);  // a direction: no unit
    if (!(o.normal.norm() > 0.0)) t.error("normal", "must not be zero");
  }
  t.finish();
}

}  // namespace

void Loader::readField(Section& s) {
  auto& p = task.params.field;
  if (auto v = s.number("fieldGain", Need::kRequired, nonNegative("mm^2"))) {
    p.fieldGain = mmSqToMSq(*v);
  }
  if (auto v = s.number("maxFieldVel", Need::kRequired, nonNegative("mm/s"))) {
    p.maxFieldVel = mmPerSToMPerS(*v);
  }
  if (auto v = s.number("influenceDistance", Need::kRequired, positive("mm"))) {
    p.influenceDistance = mmToM(*v);
  }
  // The monitor is on exactly when its distance is given, as for the threshold monitors.
  if (auto v = s.number("safetyDistance", Need::kOptional, nonNegative("mm"))) {
    p.fieldMonitor = true;
    p.safetyDistance = mmToM(*v);
  }
  double v[3];
  if (s.numbers("toolPoint", Need::kOptional, 3, anyFinite("mm"), v)) p.toolPoint = mm3(v);
  if (auto r = s.number("toolRadius", Need::kOptional, nonNegative("mm"))) p.toolRadius = mmToM(*r);
  std::vector<Section> obstacles = s.tables("obstacle", Need::kRequired);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (i >= config::kMaxFieldObstacles) {
      obstacles[i].error("", "too many obstacles: at most " +
                                 std::to_string(config::kMaxFieldObstacles) +
                                 " (core/config.hpp kMaxFieldObstacles)");
      continue;
    }
    readObstacle(obstacles[i], p.obstacles[i]);
    p.count = static_cast<std::uint8_t>(i + 1);
  }
  s.finish();
}

}  // namespace gcmsc::taskfile::detail
