// End to end in simulated time: a sequence of the paper's tasks (tasks/paper/*.toml through the
// task-file loader) predicted locally and then sent over an 8 s round-trip link with 5 % loss to
// a remote site running the real gcmsc::Gcmsc on the kinematic plant. The remote must finish
// with the same result codes and the same cycle counts as the local prediction.
// (host_sim's MuJoCo runner is not used here: see host_sim/uplink/kinematic_plant.hpp; the
// MuJoCo remote, gcmsc-sim --remote, is tested end to end over UDP by sim_remote_test.sh.)
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "host_sim/uplink/kinematic_plant.hpp"
#include "test/core/uplink/test_support.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::uplink {
namespace {

struct Outcome {
  GcmscResult result;
  std::uint32_t cycles;
};

std::uint32_t acceptAll() {
  std::uint32_t m = 0;
  for (int r = static_cast<int>(GcmscResult::kPosThreshold);
       r <= static_cast<int>(kLastGcmscResult); ++r)
    m |= resultBit(static_cast<GcmscResult>(r));
  return m;
}

std::vector<PrimitiveCommand> paperSequence() {
  const char* files[] = {"compliant_grasp", "oru_removal", "oru_insertion", "bolt_unscrew",
                         "compliant_ungrasp"};
  std::vector<PrimitiveCommand> seq;
  std::uint32_t id = 1;
  for (const char* f : files) {
    const auto r = taskfile::loadFile(std::string("tasks/paper/") + f + ".toml");
    EXPECT_TRUE(r.ok()) << r.errorText();
    if (!r.ok()) continue;
    PrimitiveCommand c;
    c.command_id = id++;
    c.accept_mask = acceptAll();
    c.params = r.task->params;
    // Bounded so the test stays short whatever the primitive's state of completion.
    if (c.params.trajectory.timeVelVal > 30) c.params.trajectory.timeVelVal = 30;
    seq.push_back(c);
  }
  return seq;
}

constexpr double kMaxTaskTime = 120.0;

std::vector<Outcome> predictLocally(const std::vector<PrimitiveCommand>& seq) {
  host::KinematicPlant plant;
  std::vector<Outcome> out;
  for (const auto& c : seq) {
    const ValidationError e = plant.host().start(c.params);
    if (!e.ok()) {
      out.push_back({GcmscResult::kInvalidParameters, 0});
      break;
    }
    const int max_steps = static_cast<int>(kMaxTaskTime / c.params.system.cartesianPeriod);
    for (int i = 0; i < max_steps && plant.primitive().running(); ++i) (void)plant.step();
    out.push_back({plant.primitive().result(), plant.primitive().status().cycle});
    if (plant.primitive().running()) break;  // did not end: the test reports it below
  }
  return out;
}

TEST(EndToEndTest, PaperSequenceOverGroundLinkMatchesLocalPrediction) {
  const auto seq = paperSequence();
  ASSERT_EQ(seq.size(), 5u);
  const auto predicted = predictLocally(seq);
  ASSERT_EQ(predicted.size(), seq.size()) << "a task did not end in the local prediction";
  for (const auto& p : predicted) {
    EXPECT_NE(p.result, GcmscResult::kRunning);
    EXPECT_NE(p.result, GcmscResult::kInvalidParameters);
  }

  linkemu::LinkEmuConfig e;
  e.delay = 4.0;
  e.jitter = 0.2;
  e.loss = 0.05;
  e.seed = 2026;
  testing::SimNet net(e);
  host::KinematicPlant plant;
  net.prim = &plant.host();
  net.step_prim = [&](double) { (void)plant.step(); };
  ASSERT_TRUE(net.grant(0));
  for (std::size_t i = 0; i < seq.size(); ++i) {
    ASSERT_EQ(net.st1->sendPrimitive(i ? MsgType::kQueue : MsgType::kStart, seq[i], net.now,
                                     net.stationPort(0)),
              SendStatus::kOk);
  }
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == seq.size(); },
                           kMaxTaskTime * static_cast<double>(seq.size()) + 60));
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const ResultReport& r = net.log[0].results[i];
    SCOPED_TRACE(i);
    std::printf("  task %zu: predicted %s (%u cycles), remote %s (%u cycles)\n", i,
                toString(predicted[i].result), predicted[i].cycles, toString(r.result),
                r.status.cycle);
    EXPECT_EQ(r.command_id, seq[i].command_id);
    EXPECT_EQ(r.kind, ResultKind::kExecuted);
    EXPECT_EQ(r.result, predicted[i].result)
        << toString(r.result) << " vs predicted " << toString(predicted[i].result);
    EXPECT_EQ(r.status.cycle, predicted[i].cycles);
  }
  EXPECT_GT(net.up[0]->counters().dropped + net.down[0]->counters().dropped, 0u);
  std::printf("  simulated %.1f s; %u retransmissions by the station\n", net.now,
              net.st1->link().counters().retransmissions);
}

}  // namespace
}  // namespace gcmsc::uplink
