// Names as data (core/enum_names.hpp): names, range checks and look-ups from one list per enum.
#include <gtest/gtest.h>

#include <string_view>

#include "core/arm/puma560_ik.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/messages.hpp"

namespace gcmsc {
namespace {

static_assert(std::string_view(toString(GcmscResult::kHandControllerLost)) ==
              "hand_controller_lost");
static_assert(enumCount<GcmscResult>() == static_cast<std::size_t>(kLastGcmscResult) + 1);
static_assert(enumCount<ParamField>() ==
              static_cast<std::size_t>(ParamField::kMaxNullSpaceVel) + 1);
static_assert(enumDeclared<uplink::MsgType>(33) && !enumDeclared<uplink::MsgType>(9));

TEST(EnumNames, NamesAreTheStableStrings) {
  EXPECT_STREQ(toString(GcmscResult::kIdle), "idle");
  EXPECT_STREQ(toString(GcmscSegment::kStopped), "stopped");
  EXPECT_STREQ(toString(GcmscMonitor::kJointSafetyLimit), "joint_safety_limit");
  EXPECT_STREQ(toString(ParamField::kMassPropMass), "massProp.mass");
  EXPECT_STREQ(toString(ParamReason::kEmptyWindow), "empty_window");
  EXPECT_STREQ(toString(puma560::IkStatus::kOutOfReach), "out of reach");
  EXPECT_STREQ(uplink::toString(uplink::MsgType::kAuthorityRelease), "authority_release");
  EXPECT_STREQ(uplink::toString(uplink::DecodeStatus::kSeqOutOfWindow), "seq_out_of_window");
  EXPECT_STREQ(uplink::toString(uplink::ReplyCode::kBadHandoverTarget), "bad_handover_target");
  EXPECT_STREQ(uplink::toString(uplink::AuthorityEvent::kHandedOver), "handed_over");
}

TEST(EnumNames, UndeclaredValuesAreUnknown) {
  EXPECT_STREQ(toString(static_cast<GcmscResult>(200)), "unknown");
  EXPECT_STREQ(uplink::toString(uplink::DecodeStatus::kCount), "unknown");
  EXPECT_STREQ(uplink::toString(uplink::ReplyCode::kCount), "unknown");
  EXPECT_STREQ(uplink::toString(static_cast<uplink::MsgType>(0)), "unknown");
}

TEST(EnumNames, RangeChecksFollowTheLists) {
  for (int v = 0; v < 256; ++v) {
    const auto b = static_cast<std::uint8_t>(v);
    EXPECT_EQ(enumDeclared<GcmscResult>(b), v <= static_cast<int>(kLastGcmscResult));
    EXPECT_EQ(enumDeclared<ParamReason>(b), v <= static_cast<int>(ParamReason::kNotRedundant));
    EXPECT_EQ(enumDeclared<uplink::ReplyCode>(b), v < static_cast<int>(uplink::ReplyCode::kCount));
    EXPECT_EQ(uplink::knownType(b),
              (v >= 1 && v <= 8) || (v >= 16 && v <= 20) || v == 32 || v == 33 || v == 34);
  }
}

TEST(EnumNames, FromName) {
  DitherWave w = DitherWave::kTriangle;
  EXPECT_TRUE(enumFromName("square", w));
  EXPECT_EQ(w, DitherWave::kSquare);
  EXPECT_FALSE(enumFromName("saw", w));
  EXPECT_EQ(w, DitherWave::kSquare);
  TeleMode m = TeleMode::kTool;
  EXPECT_TRUE(enumFromName("camera", m));
  EXPECT_EQ(m, TeleMode::kCamera);
}

}  // namespace
}  // namespace gcmsc
