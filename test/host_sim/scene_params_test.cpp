// The scenes' physical parameters as [scene] keys (host_sim/envs/*.md, "Physical parameters"):
// each is range-checked with its own error, and a value changes what the plant does (the ORU's
// holding friction above the 15 N pull keeps the pin seated). The F/T sensor's gain.
#include <gtest/gtest.h>

#include <string>

#include "host_sim/envs/envs.hpp"
#include "host_sim/plant/devices.hpp"
#include "host_sim/sim/runner.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

std::string refused(const std::string& env, const std::string& key, double v) {
  EnvOptions o;
  o.scene[key] = v;
  std::string err;
  if (makeEnv(env, o, &err)) return "built";
  return err;
}

TEST(SceneParams, EachKeyIsRangeChecked) {
  EXPECT_EQ(refused("door", "door_mass_kg", 20.0),
            "scene.door_mass_kg: must be within 0.5 .. 10 kg");
  EXPECT_EQ(refused("door", "door_hinge_tilt_deg", -1.0),
            "scene.door_hinge_tilt_deg: must be within 0 .. 10 deg");
  EXPECT_EQ(refused("door", "door_hinge_friction_nm", 2.0),
            "scene.door_hinge_friction_nm: must be within 0 .. 1 N m");
  EXPECT_EQ(refused("door", "door_hinge_damping_nms", 1.0),
            "scene.door_hinge_damping_nms: must be within 5 .. 200 N m s/rad");
  EXPECT_EQ(refused("oru", "oru_mass_kg", 0.5), "scene.oru_mass_kg: must be within 1 .. 10 kg");
  EXPECT_EQ(refused("oru", "oru_hold_friction_n", 41.0),
            "scene.oru_hold_friction_n: must be within 0 .. 40 N");
  EXPECT_EQ(refused("oru", "oru_slide_friction_n", 12.0),
            "scene.oru_slide_friction_n: must not exceed the holding friction "
            "(scene.oru_hold_friction_n)");
  EXPECT_EQ(refused("card", "card_seating_force_n", 10.0),
            "scene.card_seating_force_n: must be within 20 .. 100 N");
  EXPECT_EQ(refused("card", "card_guide_friction_n", 6.0),
            "scene.card_guide_friction_n: must be within 0 .. 5 N");
  for (const auto& [env, key, v] :
       {std::tuple<const char*, const char*, double>{"door", "door_mass_kg", 4.0},
        {"door", "door_hinge_tilt_deg", 3.0},
        {"oru", "oru_hold_friction_n", 12.0},
        {"card", "card_seating_force_n", 50.0}})
    EXPECT_EQ(refused(env, key, v), "built") << key;
  EXPECT_NE(refused("card", "door_mass_kg", 3.0).find("unknown for scene 'card'"),
            std::string::npos);
}

TEST(SceneParams, AHoldingFrictionAboveThePullKeepsTheOruSeated) {
  SimTask t = paperTask("oru_removal");
  t.task.params.monitor.endTime = 1.0;
  t.scene.values["oru_hold_friction_n"] = taskfile::SceneValue{20.0, 0, 0};
  const RunResult r = runPaper(t, 0.010);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  EXPECT_LT(r.env_final, 1.0);  // still seated
}

TEST(SceneParams, FtSensorGainScalesTheTrueWrench) {
  FtSensorSpec s;
  s.gain << 1.1, 1, 0.9, 1, 1, 2;
  s.bias << 0.5, 0, 0, 0, 0, 0;
  FtSensorModel ft(s);
  Vec6 w;
  w << 10, 10, 10, 1, 1, 1;
  ASSERT_TRUE(ft.update(0.0, w));
  EXPECT_DOUBLE_EQ(ft.reading()(0), 11.5);
  EXPECT_DOUBLE_EQ(ft.reading()(2), 9.0);
  EXPECT_DOUBLE_EQ(ft.reading()(5), 2.0);
}

}  // namespace
}  // namespace gcmsc::sim
