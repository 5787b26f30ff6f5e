#include "bondline/core/result.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace bondline {
namespace {

enum class TestCode { ok, invalid_input, busy };

Result<int, TestCode> half(int value) {
  if (value % 2 != 0) return failure(TestCode::invalid_input, std::to_string(value) + " is odd");
  return value / 2;
}

Result<std::string, TestCode> describeHalf(int value) {
  const auto halved = half(value);
  if (!halved) return halved.status();
  return std::to_string(halved.value());
}

// The success path is the controllers' hot path: an ok Status is a code and a
// null pointer, whatever a failure may carry.
static_assert(sizeof(Status<TestCode>) <= 2 * sizeof(void*));

TEST(ResultTest, GivenDefaultStatusThenOkWithNothingAttached) {
  const Status<TestCode> status;
  EXPECT_TRUE(status.ok());
  EXPECT_TRUE(static_cast<bool>(status));
  EXPECT_EQ(status.code(), TestCode::ok);
  EXPECT_TRUE(status.message().empty());
  EXPECT_TRUE(status.issues().empty());
}

TEST(ResultTest, GivenFailureThenCodeMessageAndIssuesCarried) {
  const Status<TestCode> status =
      failure(TestCode::invalid_input, "bad request", {FieldIssue{"force_n", "must be > 0, got -1"}});
  EXPECT_FALSE(status.ok());
  EXPECT_FALSE(static_cast<bool>(status));
  EXPECT_EQ(status.code(), TestCode::invalid_input);
  EXPECT_EQ(status.message(), "bad request");
  ASSERT_EQ(status.issues().size(), 1u);
  EXPECT_EQ(status.issues()[0].field, "force_n");
}

TEST(ResultTest, GivenBareFailureCodeThenMessageEmpty) {
  const Status<TestCode> status = failure(TestCode::busy);
  EXPECT_EQ(status.code(), TestCode::busy);
  EXPECT_TRUE(status.message().empty());
}

TEST(ResultTest, GivenCopiedFailureThenBothKeepTheirDetail) {
  Status<TestCode> original = failure(TestCode::busy, "first");
  const Status<TestCode> copy = original;
  original = failure(TestCode::invalid_input, "second");
  EXPECT_EQ(copy.code(), TestCode::busy);
  EXPECT_EQ(copy.message(), "first");
  EXPECT_EQ(original.message(), "second");
  original = copy;
  EXPECT_EQ(original.message(), "first");
}

TEST(ResultTest, GivenValueThenOkAndValueReadable) {
  const auto result = half(8);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.value(), 4);
  EXPECT_TRUE(result.message().empty());
  EXPECT_EQ(describeHalf(8).value(), "4");
}

TEST(ResultTest, GivenFailureThenPassedUpAcrossValueTypes) {
  const auto result = describeHalf(3);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.code(), TestCode::invalid_input);
  EXPECT_EQ(result.message(), "3 is odd");
  EXPECT_TRUE(result.value().empty());  // value-initialised
}

TEST(ResultTest, GivenFailureWithFallbackThenFallbackIsTheValue) {
  const Result<std::vector<int>, TestCode> rejected{failure(TestCode::busy), std::vector<int>{1, 2}};
  EXPECT_EQ(rejected.code(), TestCode::busy);
  EXPECT_EQ(rejected.value(), (std::vector<int>{1, 2}));
}

TEST(ResultTest, GivenOkCodeAsFailureThenLogicError) {
  EXPECT_THROW(std::ignore = failure(TestCode::ok, "not a failure"), std::logic_error);
  const Status<TestCode> ok;
  EXPECT_THROW((std::ignore = Result<int, TestCode>(ok)), std::logic_error);
}

TEST(ResultTest, GivenRvalueResultThenValueMovedOut) {
  std::vector<int> taken = Result<std::vector<int>, TestCode>(std::vector<int>{5, 6}).value();
  EXPECT_EQ(taken.size(), 2u);
}

}  // namespace
}  // namespace bondline
