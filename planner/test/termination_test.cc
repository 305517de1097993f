#include "rope/planner/termination.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace rope::planner {
namespace {

TEST(TerminationCondition, IterationLimitsCompose) {
  const auto ten = TerminationCondition::afterIterations(10);
  const auto five = TerminationCondition::afterIterations(5);
  EXPECT_FALSE(ten.shouldStop(9));
  EXPECT_TRUE(ten.shouldStop(10));
  const auto either = ten || five;
  EXPECT_TRUE(either.shouldStop(5));
  EXPECT_FALSE(either.shouldStop(4));
  const auto both = ten && five;
  EXPECT_FALSE(both.shouldStop(7));
  EXPECT_TRUE(both.shouldStop(10));
  EXPECT_FALSE(TerminationCondition::never().shouldStop(1u << 30));
  EXPECT_TRUE((TerminationCondition::never() || ten).shouldStop(10));
}

TEST(TerminationCondition, RejectsBadLimits) {
  EXPECT_THROW(TerminationCondition::afterIterations(0), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::afterSeconds(0.0), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::afterSeconds(-1.0), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::afterSeconds(std::nan("")), std::invalid_argument);
}

TEST(TerminationCondition, WallClockLimitCombinesWithIterations) {
  // No timing is asserted: a one-hour limit has not fired, the iteration limit decides.
  const auto t = TerminationCondition::afterSeconds(3600.0) || TerminationCondition::afterIterations(3);
  EXPECT_FALSE(t.shouldStop(2));
  EXPECT_TRUE(t.shouldStop(3));
}

}  // namespace
}  // namespace rope::planner
