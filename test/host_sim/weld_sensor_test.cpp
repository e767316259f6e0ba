// MuJoCo 2.2.2 misreads a weld's torque in a force/torque sensor (MujocoSim::
// weldTorqueCorrection): a payload held by a weld must read as the same payload rigidly attached.
// Static case: a fixed sensor body, tilted and turned so the world and site frames differ, with
// a 2 kg payload whose centre of mass is off the weld anchor.
#include <gtest/gtest.h>

#include <string>

#include "host_sim/plant/mujoco_sim.hpp"

namespace {

using gcmsc::sim::MujocoSim;

constexpr const char* kHead = R"(<mujoco>
  <option timestep="0.001" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="sensor" pos="0 0 1" euler="0.3 1.1 -0.4">
      <site name="S"/>
      <body name="gripper">
        <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
)";
constexpr const char* kPayload =
    R"(<inertial pos="0.2 0.05 0.1" mass="2" diaginertia="1e-2 1e-2 1e-2"/>)";
constexpr const char* kSensors =
    R"(<sensor><force name="f" site="S"/><torque name="t" site="S"/></sensor>)";

std::string rigidXml() {
  return std::string(kHead) + "        <body name=\"payload\">" + kPayload +
         "</body>\n      </body>\n    </body>\n  </worldbody>\n" + kSensors + "</mujoco>\n";
}

// body1/body2 order of the weld: the gripper (in the sensor's subtree) as either end.
std::string weldXml(bool gripper_first) {
  const std::string weld = gripper_first ? R"(<weld body1="gripper" body2="payload")"
                                         : R"(<weld body1="payload" body2="gripper")";
  return std::string(kHead) + "      </body>\n    </body>\n" +
         "    <body name=\"payload\" pos=\"0 0 1\" euler=\"0.3 1.1 -0.4\"><freejoint/>" + kPayload +
         "</body>\n  </worldbody>\n  <equality>" + weld + " solref=\"0.004 1\"/></equality>\n" +
         kSensors + "</mujoco>\n";
}

struct Reading {
  double f[3], t[3], fix[3];
};

Reading settle(const std::string& xml) {
  std::string err;
  auto sim = MujocoSim::fromXml(xml, &err);
  EXPECT_NE(sim, nullptr) << err;
  Reading r{};
  if (!sim) return r;
  for (int i = 0; i < 3000; ++i) EXPECT_EQ(sim->step(), gcmsc::sim::SimFault::kNone);
  sim->forward();
  const double* f = sim->sensorData(sim->sensorId("f"));
  const double* t = sim->sensorData(sim->sensorId("t"));
  sim->weldTorqueCorrection(sim->siteId("S"), r.fix);
  for (int k = 0; k < 3; ++k) {
    r.f[k] = f[k];
    r.t[k] = t[k];
  }
  return r;
}

TEST(WeldSensor, RigidPayloadNeedsNoCorrection) {
  const Reading r = settle(rigidXml());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.fix[k], 0.0);
  // The payload's moment about the sensor is about 4 N m: the test below is not trivially met.
  EXPECT_GT(std::abs(r.t[1]), 3.0);
}

TEST(WeldSensor, WeldedPayloadReadsAsRigidOnceCorrected) {
  const Reading rigid = settle(rigidXml());
  for (bool first : {true, false}) {
    SCOPED_TRACE(first ? "gripper is body1" : "gripper is body2");
    const Reading w = settle(weldXml(first));
    double raw_err = 0.0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(w.f[k], rigid.f[k], 1e-3);  // forces are right even in 2.2.2
      EXPECT_NEAR(w.t[k] + w.fix[k], rigid.t[k], 1e-3);
      raw_err = std::max(raw_err, std::abs(w.t[k] - rigid.t[k]));
    }
    // Uncorrected, 2.2.2 reads the weld's torque about twice (the bug this works around; if a
    // newer MuJoCo reads it right, the correction must go, and this fails to say so).
    EXPECT_GT(raw_err, 3.0);
  }
}

}  // namespace
