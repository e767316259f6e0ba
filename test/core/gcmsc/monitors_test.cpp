// Threshold monitors fire on the right sample; termination conditions with their windows;
// operator stop, sensor faults, external aborts and IK failure each give their own code.
#include <gtest/gtest.h>

#include <cmath>

#include "core/gcmsc/monitors.hpp"
#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using test::inputsAt;
using test::kDeg;
using test::nominalQ;
using test::quietParams;

GcmscParams zPush() {
  GcmscParams p = quietParams(5.0);
  p.fusion.force = true;
  p.force.selVectFc = {false, false, true, false, false, true};
  p.force.forceSetpoints(2) = 10.0;  // reading 0 -> 0.2 mm per sample
  p.force.forceGains << 2e-5, 2e-5, 2e-5, 1e-3, 1e-3, 1e-3;
  p.force.maxForceVel << 0.03, 0.03, 0.03, 1.0, 1.0, 1.0;
  return p;
}

/// Runs until stop or max cycles; returns the number of the cycle that stopped (1-based).
int runUntilStop(Gcmsc& g, GcmscInputs in, int max_cycles, GcmscResult& r,
                 void (*vary)(int, GcmscInputs&) = nullptr) {
  GcmscOutputs out;
  for (int k = 1; k <= max_cycles; ++k) {
    if (vary) vary(k, in);
    r = g.step(in, out);
    if (r != GcmscResult::kRunning) return k;
    in.q = out.q_cmd;
  }
  return -1;
}

TEST(Monitors, PosThresholdFiresOnTheRightSample) {
  GcmscParams p = zPush();
  p.monitor.posMonitor = true;
  p.monitor.posThreshold = 0.00105;  // 1.0 mm after 5 samples, 1.2 mm after 6
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscResult r;
  const GcmscInputs in = inputsAt(nominalQ());
  EXPECT_EQ(runUntilStop(g, in, 100, r), 6);
  EXPECT_EQ(r, GcmscResult::kPosThreshold);
  EXPECT_EQ(g.status().segment, GcmscSegment::kStopped);
  // The setpoint that crossed the threshold is not sent: q_cmd is the 5th cycle's.
  EXPECT_NEAR(g.status().trDel.translation().z(), 1.2e-3, 1e-12);
  // Sticky: further steps return the same code and hold.
  GcmscOutputs out;
  EXPECT_EQ(g.step(in, out), GcmscResult::kPosThreshold);
}

TEST(Monitors, OrientThresholdFiresOnTheRightSample) {
  GcmscParams p = zPush();
  p.force.forceSetpoints(5) = 0.5;  // 0.5 N m * 1e-3 rad/(N m) = 0.5 mrad per sample
  p.force.forceSetpoints(2) = 0.0;
  p.monitor.orientMonitor = true;
  p.monitor.orientThreshold = 0.0051;  // 10 samples: 5.0 mrad, 11: 5.5
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscResult r;
  EXPECT_EQ(runUntilStop(g, inputsAt(nominalQ()), 100, r), 11);
  EXPECT_EQ(r, GcmscResult::kOrientThreshold);
}

TEST(Monitors, ForceAndTorqueThresholdsFireOnTheRightSample) {
  for (int which = 0; which < 2; ++which) {
    GcmscParams p = quietParams(5.0);
    p.monitor.forceMonitor = which == 0;
    p.monitor.torqueMonitor = which == 1;
    p.monitor.forceThreshold = 20.0;
    p.monitor.torqueThreshold = 2.0;
    p.force.trForce = trans(0.0, 0.0, 0.4);  // the ORU's FORCE frame, 400 mm along z
    Gcmsc g{puma560::model()};
    ASSERT_TRUE(g.start(p, nominalQ()).ok());
    GcmscResult r;
    // Force along x at TN grows by 1 N per cycle; torque about y at FORCE = 0.4 m * F.
    const int k = runUntilStop(g, inputsAt(nominalQ()), 100, r,
                               [](int c, GcmscInputs& in) { in.wrench(0) = 1.0 * c; });
    if (which == 0) {
      EXPECT_EQ(k, 21);  // 21 N > 20 N
      EXPECT_EQ(r, GcmscResult::kForceThreshold);
    } else {
      EXPECT_EQ(k, 6);  // 0.4 * 6 = 2.4 > 2.0 (0.4 * 5 = 2.0 is not greater)
      EXPECT_EQ(r, GcmscResult::kTorqueThreshold);
    }
  }
}

TEST(Monitors, JointSafetyLimitAndNearestMonitor) {
  const ArmModel<6> arm = puma560::model();
  JointVec<6> q = nominalQ();
  q(0) = arm.dh[0].q_max - 0.1025;
  GcmscParams p = quietParams(5.0);
  p.monitor.jSafetyMonitor = true;
  p.monitor.jSafetyLimit = Vec6::Constant(0.05);
  p.monitor.jSafetyLimit(4) = 0.0;  // wrist singularity not monitored here
  Gcmsc g{arm};
  ASSERT_TRUE(g.start(p, q).ok());
  GcmscInputs in = inputsAt(q);
  GcmscOutputs out;
  int stop = -1;
  for (int k = 1; k <= 100; ++k) {
    in.q(0) = q(0) + 0.005 * k;  // the measured base joint drifts towards q_max
    const GcmscResult r = g.step(in, out);
    if (r != GcmscResult::kRunning) {
      EXPECT_EQ(r, GcmscResult::kJointSafetyLimit);
      stop = k;
      break;
    }
    EXPECT_EQ(g.status().nearest_monitor, GcmscMonitor::kJointSafetyLimit);
    EXPECT_NEAR(g.status().nearest_ratio, 0.05 / (arm.dh[0].q_max - in.q(0)), 1e-9);
  }
  EXPECT_EQ(stop, 11);  // distance 0.1025 - 0.005 k < 0.05 first at k = 11
}

TEST(TerminationMonitor, ErrorWindowMeanAndVelocity) {
  MonitorParams mp;
  mp.endTransErr = 0.0015;
  mp.endTransVel = 0.004;
  TerminationMonitor m;
  m.reset(3, select_bit::kEndTransErr);
  // transErr samples 3, 2, 1, 1 mm: means over 3 = 2 (not < 1.5), then 1.333 (< 1.5)
  const double v[] = {0.003, 0.002, 0.001, 0.001};
  std::uint8_t met[4];
  for (int i = 0; i < 4; ++i) {
    TerminationSample s;
    s.trans_err = v[i];
    met[i] = m.add(s, mp);
  }
  EXPECT_EQ(met[0], 0);
  EXPECT_EQ(met[1], 0);
  EXPECT_EQ(met[2], 0);  // window full, mean 2 mm
  EXPECT_EQ(met[3], select_bit::kEndTransErr);
  EXPECT_NEAR(m.means()[0], 0.004 / 3, 1e-15);
  // Velocity: the rate of change of that mean, (4/3 - 2) mm / 0.2 s in magnitude.
  EXPECT_NEAR(m.means()[2], (2.0 - 4.0 / 3.0) * 1e-3 / 0.2, 1e-12);
  // A velocity selection needs n + 1 samples.
  TerminationMonitor mv;
  mv.reset(3, select_bit::kEndTransVel);
  std::uint8_t last = 0;
  for (int i = 0; i < 4; ++i) {
    TerminationSample s;
    s.trans_err = v[i];
    last = mv.add(s, mp);
    EXPECT_EQ(mv.full(), i == 3);
  }
  EXPECT_EQ(last, select_bit::kEndTransVel);
}

// Paper Sec. V: "The endTransVel and endAngVel parameters are the rate of change of the
// endTransErr and endAngErr conditions" (and "The endForceVel and endTorqueVel parameters are
// the rate of change of the endForceErr and endTorqueErr conditions"), each condition being "a
// moving average of data sampled each 200 ms over a window of testTime ms".
TEST(TerminationMonitor, RateIsTheRateOfChangeOfTheMovingAverage) {
  MonitorParams mp;
  mp.endTransVel = 0.002;  // 2 mm/s
  mp.endForceVel = 1.0;    // 1 N/s
  const std::uint8_t sel = select_bit::kEndTransVel | select_bit::kEndForceVel;
  // A condition oscillating about a steady level (1, 3, 1, 3, ... mm; 4, 6, 4, ... N) has a
  // steady two-sample average: its rate of change is 0, although each sample changes by 10 mm/s
  // and 10 N/s.
  TerminationMonitor osc;
  osc.reset(2, sel);
  std::uint8_t met = 0;
  for (int k = 0; k < 6; ++k) {
    TerminationSample s;
    s.trans_err = k % 2 == 0 ? 0.001 : 0.003;
    s.force_err = k % 2 == 0 ? 4.0 : 6.0;
    met = osc.add(s, mp);
    if (k >= 2) {
      EXPECT_NEAR(osc.means()[2], 0.0, 1e-15) << k;
      EXPECT_NEAR(osc.means()[6], 0.0, 1e-12) << k;
      EXPECT_EQ(met, sel) << k;
    }
  }
  // A steady ramp of 0.6 mm and 0.3 N per sample, with noise of +-0.5 mm and +-1 N on alternate
  // samples, over a window of 4: the average's rate of change is the ramp's 3 mm/s and 1.5 N/s
  // (the noise cancels over an even window), above the limits.
  TerminationMonitor ramp;
  ramp.reset(4, sel);
  for (int k = 0; k < 9; ++k) {
    TerminationSample s;
    const double noise = k % 2 == 0 ? 1.0 : -1.0;
    s.trans_err = 0.0006 * k + 0.0005 * noise;
    s.force_err = 0.3 * k + 1.0 * noise;
    met = ramp.add(s, mp);
    EXPECT_EQ(ramp.full(), k >= 4) << k;
  }
  EXPECT_NEAR(ramp.means()[2], 0.003, 1e-12);
  EXPECT_NEAR(ramp.means()[6], 1.5, 1e-12);
  EXPECT_EQ(met, 0);
}

// Paper Sec. V: "a moving average of data sampled each 200 ms over a window of testTime ms". The
// window holds the whole samples inside it; below one sample it is empty and rejected.
TEST(TerminationMonitor, WindowSamplesOfTestTime) {
  EXPECT_EQ(monitorWindowSamples(1.0), 5u);
  EXPECT_EQ(monitorWindowSamples(1.1), 5u);  // not a multiple of 200 ms: rounded down
  EXPECT_EQ(monitorWindowSamples(1.199), 5u);
  EXPECT_EQ(monitorWindowSamples(0.2), 1u);
  EXPECT_EQ(monitorWindowSamples(0.6), 3u);   // 0.6 / 0.2 is 2.9999999999999996 in binary
  EXPECT_EQ(monitorWindowSamples(0.19), 0u);  // empty
  EXPECT_EQ(monitorWindowSamples(std::nan("")), 0u);
  EXPECT_EQ(monitorWindowSamples(1e300), config::kMaxMonitorWindowSamples + 1);
  GcmscParams p = quietParams(1.0);
  p.monitor.testTime = 0.3;  // one sample
  EXPECT_TRUE(validate(p).ok());
  p.monitor.testTime = 0.15;
  EXPECT_EQ(validate(p).field, ParamField::kTestTime);
  EXPECT_EQ(validate(p).reason, ParamReason::kEmptyWindow);
}

// Paper Sec. V: "The endTransErr condition is the magnitude of the trDel transform p vector
// including only the position degree of freedom components." Position DOFs are the DOFs
// selVectFc leaves to position control, along the FORCE axes.
TEST(TerminationMonitor, EndTransErrCountsOnlyThePositionDofs) {
  const Vec3 p(0.003, 0.004, 0.012);
  const SelVect z_force{false, false, true, false, false, false};
  EXPECT_NEAR(positionDofError(p, Mat3::Identity(), z_force, true), 0.005, 1e-15);
  EXPECT_NEAR(positionDofError(p, Mat3::Identity(), z_force, false), 0.013, 1e-15);
  const SelVect all{true, true, true, true, true, true};
  EXPECT_EQ(positionDofError(p, Mat3::Identity(), all, true), 0.0);
  // FORCE turned 90 deg about NOM x: FORCE z is NOM -y, so z force control leaves NOM x and z.
  const Mat3 rx = Eigen::AngleAxisd(90 * kDeg, Vec3::UnitX()).toRotationMatrix();
  EXPECT_NEAR(positionDofError(p, rx, z_force, true), std::hypot(0.003, 0.012), 1e-15);
}

// In the loop: force control pushes along z (a force-controlled DOF) without limit, so |trDel p|
// grows; the position DOFs x and y stay at 0 and endTransErr is met once the window is full.
TEST(Termination, EndTransErrIgnoresForceControlledMotion) {
  GcmscParams p = zPush();
  p.trajectory.timeVelVal = 0.1;
  p.monitor.select = select_bit::kEndTransErr;
  p.monitor.endTransErr = 1e-4;
  p.monitor.testTime = 0.4;
  p.monitor.endTime = 5.0;
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscResult r;
  EXPECT_EQ(runUntilStop(g, inputsAt(nominalQ()), 1000, r), 10 + 40);
  EXPECT_EQ(r, GcmscResult::kEndConditionsMet);
  EXPECT_GT(std::abs(g.status().trDel.translation().z()), 0.005);  // force control moved along z
}

TEST(TerminationMonitor, EachConditionBit) {
  MonitorParams mp;  // defaults: 1 mm, 0.01 rad, 1 mm/s, 0.01 rad/s, 1 N, 0.1 N m, 1 N/s, 0.1 N m/s
  for (int b = 0; b < select_bit::kCount; ++b) {
    const auto bit = static_cast<std::uint8_t>(1u << b);
    TerminationMonitor m;
    m.reset(2, bit);
    // Two constant samples, then a third: all quantities constant -> every rate 0.
    TerminationSample big;
    big.trans_err = 0.002;
    big.ang_err = 0.02;
    big.force_err = 2.0;
    big.torque_err = 0.2;
    TerminationSample small;
    small.trans_err = 0.0005;
    small.ang_err = 0.005;
    small.force_err = 0.5;
    small.torque_err = 0.05;
    const bool is_vel = (bit & (select_bit::kEndTransVel | select_bit::kEndAngVel |
                                select_bit::kEndForceVel | select_bit::kEndTorqueVel)) != 0;
    std::uint8_t met = 0;
    if (is_vel) {
      // Error level constant but large: rate 0 -> satisfied once 3 samples are in.
      for (int i = 0; i < 3; ++i) met = m.add(big, mp);
      EXPECT_EQ(met, bit) << b;
      // A jump big -> small makes the rate large: not satisfied.
      met = m.add(small, mp);
      EXPECT_EQ(met, 0) << b;
    } else {
      m.add(big, mp);
      met = m.add(big, mp);
      EXPECT_EQ(met, 0) << b;
      met = m.add(small, mp);  // mean (big + small) / 2 still above
      EXPECT_EQ(met, 0) << b;
      met = m.add(small, mp);
      EXPECT_EQ(met, bit) << b;
    }
  }
}

// In the loop: springs restore trDel in the ending segment until endTransErr (window 0.4 s) is
// met; the result comes on a 200 ms sample.
TEST(Termination, EndConditionsMetInTheEndingSegmentOnly) {
  GcmscParams p = zPush();
  p.trajectory.timeVelVal = 0.1;  // 10 nominal cycles of force control
  p.fusion.springs = true;
  p.springs.selVectSp = {true, true, true, false, false, false};
  p.springs.springGains = Vec4(0.05, 0.05, 0.05, 0.0);
  p.springs.maxSpringVel = Vec4(0.1, 0.1, 0.1, 0.0);
  p.force.selVectFc = {false, false, false, false, false, true};  // only torque, zero error
  p.force.forceSetpoints.setZero();
  p.monitor.select = select_bit::kEndTransErr;
  p.monitor.endTransErr = 1e-3;
  p.monitor.testTime = 0.4;
  p.monitor.endTime = 5.0;
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscResult r;
  // trDel is 0 throughout: condition true, but not tested in the nominal segment; in the ending
  // segment samples at 0.2 s, 0.4 s -> window of 2 full at 0.4 s = ending cycle 40.
  EXPECT_EQ(runUntilStop(g, inputsAt(nominalQ()), 1000, r), 10 + 40);
  EXPECT_EQ(r, GcmscResult::kEndConditionsMet);
  EXPECT_EQ(g.status().conditions_met, select_bit::kEndTransErr);
}

TEST(Termination, EndTimeWhenConditionsNeverMet) {
  GcmscParams p = zPush();  // keeps pushing: transErr grows
  p.trajectory.timeVelVal = 0.05;
  p.monitor.select = select_bit::kEndTransErr | select_bit::kEndForceErr;
  p.monitor.endTime = 1.0;
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscResult r;
  EXPECT_EQ(runUntilStop(g, inputsAt(nominalQ()), 1000, r), 5 + 100);
  EXPECT_EQ(r, GcmscResult::kEndTime);
}

TEST(Results, OperatorStopSensorFaultAbortAndCodes) {
  const GcmscParams p = zPush();
  {
    Gcmsc g{puma560::model()};
    ASSERT_TRUE(g.start(p, nominalQ()).ok());
    GcmscResult r;
    EXPECT_EQ(runUntilStop(g, inputsAt(nominalQ()), 100, r,
                           [](int c, GcmscInputs& in) { in.operator_stop = c == 7; }),
              7);
    EXPECT_EQ(r, GcmscResult::kOperatorStop);
  }
  {
    Gcmsc g{puma560::model()};
    ASSERT_TRUE(g.start(p, nominalQ()).ok());
    GcmscResult r;
    EXPECT_EQ(runUntilStop(g, inputsAt(nominalQ()), 100, r,
                           [](int c, GcmscInputs& in) { in.wrench_age = c == 3 ? 0.1 : 0.0; }),
              3);
    EXPECT_EQ(r, GcmscResult::kSensorFault);
  }
  {
    Gcmsc g{puma560::model()};
    ASSERT_TRUE(g.start(p, nominalQ()).ok());
    GcmscInputs in = inputsAt(nominalQ());
    in.wrench(1) = std::numeric_limits<double>::quiet_NaN();
    GcmscOutputs out;
    EXPECT_EQ(g.step(in, out), GcmscResult::kSensorFault);
    EXPECT_TRUE(out.q_cmd.isApprox(nominalQ()));  // held
  }
  {
    Gcmsc g{puma560::model()};
    ASSERT_TRUE(g.start(p, nominalQ()).ok());
    g.abort(GcmscResult::kDeadlineMissed);
    GcmscOutputs out;
    EXPECT_EQ(g.step(inputsAt(nominalQ()), out), GcmscResult::kDeadlineMissed);
    g.abort(GcmscResult::kLinkLoss);  // already stopped: first cause kept
    EXPECT_EQ(g.result(), GcmscResult::kDeadlineMissed);
  }
  // Distinct stable names for every code.
  const GcmscResult all[] = {GcmscResult::kIdle,
                             GcmscResult::kRunning,
                             GcmscResult::kPosThreshold,
                             GcmscResult::kOrientThreshold,
                             GcmscResult::kForceThreshold,
                             GcmscResult::kTorqueThreshold,
                             GcmscResult::kJointSafetyLimit,
                             GcmscResult::kEndConditionsMet,
                             GcmscResult::kEndTime,
                             GcmscResult::kOperatorStop,
                             GcmscResult::kInvalidParameters,
                             GcmscResult::kIkFailure,
                             GcmscResult::kSensorFault,
                             GcmscResult::kDeadlineMissed,
                             GcmscResult::kLinkLoss,
                             GcmscResult::kAborted,
                             GcmscResult::kSensorStale,
                             GcmscResult::kAmplifierFault,
                             GcmscResult::kHeartbeatLost,
                             GcmscResult::kBusOff,
                             GcmscResult::kHandControllerLost,
                             GcmscResult::kObstacleDistance,
                             GcmscResult::kOperatorEnd};
  static_assert(sizeof(all) / sizeof(all[0]) == static_cast<std::size_t>(kLastGcmscResult) + 1,
                "every result code is listed");
  for (auto a : all) {
    EXPECT_STRNE(toString(a), "unknown");
    for (auto b : all) {
      if (a != b) {
        EXPECT_STRNE(toString(a), toString(b));
      }
    }
  }
}

TEST(Results, IkFailureWhenForceControlPushesOutOfReach) {
  GcmscParams p = zPush();
  p.force.forceSetpoints(2) = -1e4;  // drive along +z (out along the approach vector) at 1 m/s
  p.force.forceGains(2) = 0.01;
  p.force.maxForceVel(2) = 1.0;
  p.trajectory.timeVelVal = 10.0;
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscResult r;
  const int k = runUntilStop(g, inputsAt(nominalQ()), 500, r);
  EXPECT_GT(k, 1);
  EXPECT_EQ(r, GcmscResult::kIkFailure);
}

}  // namespace
}  // namespace gcmsc
