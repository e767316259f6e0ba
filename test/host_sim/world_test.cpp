// World descriptions of the simulated remote site (host_sim/sim/world.hpp): the loader's checks,
// and the WorldRunner's scene change (the arm carried over, a new plant around it) and per-part
// operator script, on the direct path (fast) but for the change-out's grasp (the CAN gripper).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "host_sim/sim/world.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

std::string writeWorld(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream f(path);
  f << "[world]\nname = \"t\"\ntask_dir = \"" << std::filesystem::current_path().string()
    << "/tasks/paper\"\n"
    << body;
  return path;
}

TEST(WorldFile, ChangeOutExampleHasTwoScenesOverFiveParts) {
  const auto w = loadWorld("tools/umi/examples/oru_changeout.world.toml");
  ASSERT_TRUE(w.ok()) << w.errorText();
  ASSERT_EQ(w.world->parts.size(), 5u);
  const char* envs[] = {"grapple_lug", "oru", "oru", "oru", "grapple_lug", "grapple_lug"};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(w.world->envAt(k), envs[k]) << k;
  // The world's gripper = "none" overrides the scenes' [task] gripper (close, open): the
  // stations' gripper steps close and open the fingers.
  EXPECT_EQ(w.world->parts[0].gripper, "none");
  EXPECT_EQ(w.world->parts[2].gripper, "none");  // a part without a scene
  EXPECT_EQ(w.world->parts[4].gripper, "none");
  // Without a gripper key a part takes its scene file's [task] gripper.
  const auto d = loadWorld(writeWorld("w7.toml", "[[part]]\nscene = \"compliant_grasp.toml\"\n"));
  ASSERT_TRUE(d.ok()) << d.errorText();
  EXPECT_EQ(d.world->parts[0].gripper, "close");
}

TEST(WorldFile, BadFilesAreRefusedNamingThePlace) {
  auto w =
      loadWorld(writeWorld("w1.toml", "[[part]]\nscene = \"oru_removal.toml\"\nopertor = 1\n"));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.errorText().find("w1.toml:6:11:"), std::string::npos) << w.errorText();
  EXPECT_NE(w.errorText().find("unknown key 'opertor'"), std::string::npos);
  w = loadWorld(writeWorld("w2.toml", "[[part]]\ngripper = \"close\"\n"));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.errorText().find("the first part needs"), std::string::npos) << w.errorText();
  w = loadWorld(
      writeWorld("w3.toml", "[[part]]\nscene = \"oru_removal.toml\"\ngripper = \"grab\"\n"));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.errorText().find("gripper: one of"), std::string::npos) << w.errorText();
  w = loadWorld(writeWorld(
      "w4.toml",
      "[[part]]\nscene = \"oru_removal.toml\"\n[[part]]\nscene = \"bolt_unscrew.toml\"\n"));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.errorText().find("cannot follow another scene"), std::string::npos) << w.errorText();
  w = loadWorld(writeWorld(
      "w5.toml", "[[part]]\nscene = \"oru_removal.toml\"\noperator = \"oru_removal.toml\"\n"));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.errorText().find("has no [operator] script"), std::string::npos) << w.errorText();
  // The bolt may be the first scene (built at its own start posture).
  w = loadWorld(writeWorld("w6.toml", "[[part]]\nscene = \"bolt_unscrew.toml\"\n"));
  EXPECT_TRUE(w.ok()) << w.errorText();
}

GcmscResult runToEnd(WorldRunner& r, const GcmscParams& p) {
  const ValidationError e = r.start(p);
  EXPECT_TRUE(e.ok()) << toString(e.field) << " " << toString(e.reason);
  while (r.running()) (void)r.tick();
  EXPECT_FALSE(r.faulted()) << r.faultText();
  return r.status().result;
}

TEST(WorldRunner, SceneChangeCarriesTheArmIntoTheOruSceneAndTheRemovalPullsItOut) {
  const auto w = loadWorld("tools/umi/examples/oru_changeout.world.toml");
  ASSERT_TRUE(w.ok()) << w.errorText();
  // CAN path: the world performs no gripper action; the fingers close by a gripper command on
  // the CAN gripper, as the station's gripper step has the remote do.
  RunOptions o;
  WorldRunner r(*w.world, o);
  ASSERT_TRUE(r.setup()) << r.progress().error;
  ASSERT_TRUE(r.runner().gripperFitted());
  board::GripperRequest close;
  close.op = board::GripperOp::kClose;
  close.force_limit_n = 20.0;
  close.timeout_s = 10.0;
  ASSERT_EQ(r.runner().startGripper(close), board::GripperRequestError::kOk);
  while (r.runner().gripper().running() && !r.faulted()) (void)r.tick();
  EXPECT_EQ(r.runner().gripper().result(), board::GripperResult::kClosedOnObject);
  EXPECT_EQ(r.started(), 0u) << "a gripper command is not a primitive";
  EXPECT_EQ(runToEnd(r, paperTask("compliant_grasp").task.params), GcmscResult::kEndConditionsMet);
  EXPECT_NEAR(r.envValue(), 0.0, 0.5);  // the lug centred
  EXPECT_EQ(r.sceneEnv(), "grapple_lug");
  const double t_grasp = r.time();
  EXPECT_EQ(runToEnd(r, paperTask("oru_removal").task.params), GcmscResult::kPosThreshold);
  EXPECT_EQ(r.sceneEnv(), "oru");
  EXPECT_EQ(r.scenes(), 2);
  EXPECT_NE(r.lastChange().find("new scene 'oru'"), std::string::npos) << r.lastChange();
  // The world's clock runs on: the removal's 5.6 s plus the new scene's 0.5 s settle.
  EXPECT_GT(r.time(), t_grasp + r.status().time + 0.45);
  EXPECT_GT(r.envValue(), 150.0);  // pulled out of the connector built around the arm
  EXPECT_EQ(r.started(), 2u);
}

TEST(WorldRunner, AnInvalidSetChangesNothing) {
  const auto w = loadWorld("tools/umi/examples/oru_changeout.world.toml");
  ASSERT_TRUE(w.ok());
  RunOptions o;
  o.direct = true;
  WorldRunner r(*w.world, o);
  ASSERT_TRUE(r.setup());
  GcmscParams p = paperTask("compliant_grasp").task.params;
  p.force.forceGains(0) = -1.0;
  EXPECT_FALSE(r.start(p).ok());
  EXPECT_EQ(r.started(), 0u);
  EXPECT_EQ(r.scenes(), 1);
}

TEST(WorldRunner, ThePartsOperatorScriptDrivesTheHandController) {
  // The same card_insertion parameter set: with the world's operator script the card goes in
  // about 40 mm; with a one-scene world (the hand controller at rest) it stays at 10 mm.
  const auto w = loadWorld("tools/umi/examples/card_teleop.world.toml");
  ASSERT_TRUE(w.ok()) << w.errorText();
  RunOptions o;
  o.direct = true;
  const GcmscParams p = paperTask("card_insertion").task.params;
  WorldRunner scripted(*w.world, o);
  ASSERT_TRUE(scripted.setup());
  EXPECT_EQ(runToEnd(scripted, p), GcmscResult::kEndTime);
  EXPECT_GT(scripted.envValue(), 40.0);
  WorldRunner still(worldOfScene(paperTask("card_insertion")), o);
  ASSERT_TRUE(still.setup());
  EXPECT_EQ(runToEnd(still, p), GcmscResult::kEndTime);
  EXPECT_NEAR(still.envValue(), 10.0, 1.0);
}

}  // namespace
}  // namespace gcmsc::sim
