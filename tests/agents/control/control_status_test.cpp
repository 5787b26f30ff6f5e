// The controllers' failure codes in words (agents/control/control_status.hpp):
// the skill agent puts them into the reason it gives for a rejected setpoint.
#include "bondline/agents/control/control_status.hpp"

#include <gtest/gtest.h>

#include <string>

namespace bondline::control {
namespace {

TEST(ControlStatusTest, GivenEachCodeThenItsNameSaysWhatWasRejected) {
  EXPECT_STREQ(toString(ControlCode::ok), "ok");
  EXPECT_STREQ(toString(ControlCode::non_finite_input), "non-finite input");
  EXPECT_STREQ(toString(ControlCode::non_positive_dt), "non-positive dt");
}

TEST(ControlStatusTest, GivenAValueOutsideTheEnumThenUnknownRatherThanGarbage) {
  EXPECT_STREQ(toString(static_cast<ControlCode>(99)), "unknown");
}

}  // namespace
}  // namespace bondline::control
