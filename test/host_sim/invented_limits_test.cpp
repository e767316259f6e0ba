// maxForceVel values that are not in the paper must not shape the paper's outcome: in every
// paper task whose file invents its maxForceVel (tasks/README.md), force control's commanded
// velocity stays within the limit in every DOF, for the whole run (GcmscOutputs::
// force_vel_limited, counted per FORCE DOF by the runner), at the file's 10 ms. The tasks with
// the paper's own
// maxForceVel (oru_removal, oru_insertion, card_unseat) are where the limit binds by design; their
// tests assert that it does.
#include <gtest/gtest.h>

#include <string>

#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

struct Invented {
  const char* task;
  unsigned dofs;  ///< FORCE DOFs (bit i) where the file says the limit does not bind
};

class InventedMaxForceVel : public ::testing::TestWithParam<Invented> {};

TEST_P(InventedMaxForceVel, NeverLimitsForceControl) {
  const RunResult r = runPaper(GetParam().task, 0.0);
  ASSERT_TRUE(r.started) << r.error;
  for (std::size_t i = 0; i < r.force_vel_limited_cycles.size(); ++i) {
    if (((GetParam().dofs >> i) & 1u) == 0) continue;
    EXPECT_EQ(r.force_vel_limited_cycles[i], 0u) << GetParam().task << " FORCE DOF " << i;
  }
}

constexpr unsigned kAll = 0x3F;
constexpr unsigned kTranslations = 0x07;

// dome_cleaning: translations only; its file says the rotation limit binds in host_sim's dome.
INSTANTIATE_TEST_SUITE_P(
    PaperTasks, InventedMaxForceVel,
    ::testing::Values(Invented{"bolt_screw", kAll}, Invented{"bolt_seating", kAll},
                      Invented{"bolt_unscrew", kAll}, Invented{"card_insertion", kAll},
                      Invented{"card_seat", kAll}, Invented{"card_slide", kAll},
                      Invented{"compliant_grasp", kAll}, Invented{"compliant_ungrasp", kAll},
                      Invented{"dome_cleaning", kTranslations}, Invented{"door_close", kAll},
                      Invented{"door_open_auto", kAll}, Invented{"door_open_auto_nosprings", kAll},
                      Invented{"door_open_teleop", kAll}));

// The paper's own limit binds where the paper says it does (Sec. VIII: "the maxForceVel of 30
// mm/sec limited the velocity due to force control to 30 mm/sec so that the force could not
// reach its setpoint"): the counter is not blind.
TEST(PapersMaxForceVel, LimitsTheOruRemovalAlongZ) {
  const RunResult r = runPaper("oru_removal", 0.0);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_GT(r.force_vel_limited_cycles[2], 100u);
}

}  // namespace
}  // namespace gcmsc::sim
