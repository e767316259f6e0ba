// The termination rule of Sec. V: "The end motion continues until all of the specified
// termination conditions are satisfied or until the time limit given by the endTime input
// parameter is passed", and "Satisfaction of a termination condition means that its magnitude is
// less than its associated input parameter limit."
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/gcmsc/monitors.hpp"
#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using test::inputsAt;
using test::nominalQ;
using test::quietParams;

// Ending segment with trDel's translation held at 0 (endTransErr always satisfied) and a
// constant 5 N m torque error about FORCE z (force control rotates slowly toward it, never
// reaching it at 0.05 rad/s). endTorqueErr's limit decides whether the second condition holds.
GcmscResult runTwoConditions(double end_torque_err, int& cycles, std::uint8_t& met) {
  GcmscParams p = quietParams(0.1);
  p.fusion.force = true;
  p.force.selVectFc = {false, false, false, false, false, true};
  p.force.forceSetpoints(5) = 5.0;
  p.force.forceGains(5) = 1e-4;
  p.force.maxForceVel(5) = 0.05;
  p.monitor.select = select_bit::kEndTransErr | select_bit::kEndTorqueErr;
  p.monitor.endTransErr = 1e-3;
  p.monitor.endTorqueErr = end_torque_err;
  p.monitor.testTime = 0.4;
  p.monitor.endTime = 1.0;
  Gcmsc g{puma560::model()};
  EXPECT_TRUE(g.start(p, nominalQ()).ok());
  GcmscInputs in = inputsAt(nominalQ());
  GcmscOutputs out;
  GcmscResult r = GcmscResult::kRunning;
  for (cycles = 1; cycles <= 1000; ++cycles) {
    r = g.step(in, out);
    if (r != GcmscResult::kRunning) break;
    in.q = out.q_cmd;
  }
  met = g.status().conditions_met;
  return r;
}

TEST(TerminationRule, OneOfTwoSelectedConditionsMetDoesNotEndTheMotion) {
  int cycles = 0;
  std::uint8_t met = 0;
  // |torque error| stays near 5 N m, above 0.1: only endTransErr holds, so the end motion runs
  // to endTime (10 nominal cycles + 100 ending cycles of 10 ms).
  EXPECT_EQ(runTwoConditions(0.1, cycles, met), GcmscResult::kEndTime);
  EXPECT_EQ(cycles, 10 + 100);
  EXPECT_EQ(met, select_bit::kEndTransErr);
}

TEST(TerminationRule, BothSelectedConditionsMetEndsTheMotion) {
  int cycles = 0;
  std::uint8_t met = 0;
  // The same run with a torque limit the error is below: both hold once the 0.4 s window is full
  // (samples at 0.2 s and 0.4 s of the ending segment).
  EXPECT_EQ(runTwoConditions(10.0, cycles, met), GcmscResult::kEndConditionsMet);
  EXPECT_EQ(cycles, 10 + 40);
  EXPECT_EQ(met, select_bit::kEndTransErr | select_bit::kEndTorqueErr);
}

// For each condition: a window whose value equals the limit is not satisfied; the next double
// above the mean as the limit is.
TEST(TerminationRule, AConditionHoldsOnlyStrictlyBelowItsLimit) {
  TerminationSample a, b;
  a.trans_err = 0.0013;
  a.ang_err = 0.017;
  a.force_err = 1.7;
  a.torque_err = 0.13;
  b.trans_err = 0.0011;
  b.ang_err = 0.011;
  b.force_err = 1.1;
  b.torque_err = 0.11;
  for (int bit_index = 0; bit_index < select_bit::kCount; ++bit_index) {
    const auto bit = static_cast<std::uint8_t>(1u << bit_index);
    TerminationMonitor probe;
    probe.reset(2, bit);
    MonitorParams mp;
    // a, b, b: the error means and the rate of change of the mean (|b - a| / 0.4 s) are > 0.
    probe.add(a, mp);
    probe.add(b, mp);
    probe.add(b, mp);
    const double mean = probe.means()[static_cast<std::size_t>(bit_index)];
    ASSERT_GT(mean, 0.0) << bit_index;
    for (const bool just_above : {false, true}) {
      const double limit =
          just_above ? std::nextafter(mean, std::numeric_limits<double>::infinity()) : mean;
      double* limits[8] = {&mp.endTransErr, &mp.endAngErr,    &mp.endTransVel, &mp.endAngVel,
                           &mp.endForceErr, &mp.endTorqueErr, &mp.endForceVel, &mp.endTorqueVel};
      *limits[bit_index] = limit;
      TerminationMonitor m;
      m.reset(2, bit);
      m.add(a, mp);
      m.add(b, mp);
      EXPECT_EQ(m.add(b, mp), just_above ? bit : 0)
          << "bit " << bit_index << " limit " << (just_above ? "above" : "equal to") << " the mean";
    }
  }
}

}  // namespace
}  // namespace gcmsc
