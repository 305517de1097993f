// MotionChecker (src/motion_chain.h) gives the answers of the SpaceInformation's checkMotion, so
// that every path RRTRope and ropeShortcutPath certify with it passes PathGeometric::check().

#include "motion_chain.h"

#include "box_worlds.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace rope::geometric::detail {
namespace {

namespace ob = ompl::base;

// Random valid states of a box world, from a sampler seeded by ompl::RNG::setSeed.
std::vector<ob::State*> validStates(const ob::SpaceInformation& si, std::size_t n) {
  auto sampler = si.allocStateSampler();
  std::vector<ob::State*> out;
  while (out.size() < n) {
    ob::State* s = si.allocState();
    sampler->sampleUniform(s);
    if (si.isValid(s)) {
      out.push_back(s);
    } else {
      si.freeState(s);
    }
  }
  return out;
}

// Every answer of the checker against the SpaceInformation's own checkMotion, on `pairs` random
// motions cut into 1..12 pieces. Returns how many chains were valid.
std::size_t expectSameAnswers(const ob::SpaceInformationPtr& si, std::size_t pairs) {
  MotionChecker checker(*si);
  std::vector<ob::State*> states = validStates(*si, 2 * pairs);
  ompl::RNG rng(7);
  std::size_t valid_chains = 0;
  ob::State* last = si->allocState();
  ob::State* last_ref = si->allocState();
  for (std::size_t k = 0; k < pairs; ++k) {
    const ob::State* a = states[2 * k];
    const ob::State* b = states[2 * k + 1];
    EXPECT_EQ(checker.checkMotion(a, b), si->checkMotion(a, b)) << "motion " << k;
    std::pair<ob::State*, double> lv{last, -1.0};
    std::pair<ob::State*, double> lv_ref{last_ref, -1.0};
    const bool prefix = checker.checkMotion(a, b, lv);
    EXPECT_EQ(prefix, si->checkMotion(a, b, lv_ref)) << "motion " << k;
    if (!prefix) {
      EXPECT_DOUBLE_EQ(lv.second, lv_ref.second) << "motion " << k;
      EXPECT_TRUE(si->equalStates(lv.first, lv_ref.first)) << "motion " << k;
    }
    const auto pieces = static_cast<std::size_t>(rng.uniformInt(1, 12));
    std::uint64_t checks = 0;
    const ChainCheck c =
        checker.checkChain(a, b, pieces, ob::plannerNonTerminatingCondition(), checks);
    std::vector<ob::State*> inner = innerStates(*si, a, b, pieces);
    std::vector<const ob::State*> nodes{a};
    nodes.insert(nodes.end(), inner.begin(), inner.end());
    nodes.push_back(b);
    bool every_piece = true;
    for (std::size_t p = 0; p + 1 < nodes.size() && every_piece; ++p) {
      every_piece = si->checkMotion(nodes[p], nodes[p + 1]);
    }
    EXPECT_EQ(c == ChainCheck::kValid, every_piece) << "chain " << k << ", " << pieces << " pieces";
    EXPECT_NE(c, ChainCheck::kStopped);
    EXPECT_GE(checks, 1U);
    if (c == ChainCheck::kValid) {
      ++valid_chains;
      std::vector<ob::State*> taken = checker.takeInner();
      EXPECT_EQ(taken.size(), inner.size());
      if (taken.size() != inner.size()) return valid_chains;
      for (std::size_t p = 0; p < taken.size(); ++p) {
        EXPECT_TRUE(si->equalStates(taken[p], inner[p])) << "chain " << k << ", node " << p;
      }
      freeStates(*si, taken);
    }
    freeStates(*si, inner);
  }
  si->freeState(last);
  si->freeState(last_ref);
  freeStates(*si, states);
  return valid_chains;
}

class MotionCheckerTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MotionCheckerTest, GivesTheAnswersOfOmplsDiscreteMotionValidator) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(11);
  auto problem = worlds::makeProblem(GetParam());
  problem.setup->setup();
  const auto si = problem.setup->getSpaceInformation();
  ASSERT_TRUE(MotionChecker(*si).reproducesValidator());
  const std::size_t valid = expectSameAnswers(si, 400);
  // Both answers are exercised.
  EXPECT_GT(valid, 10U);
  EXPECT_LT(valid, 390U);
}

INSTANTIATE_TEST_SUITE_P(BoxWorlds, MotionCheckerTest,
                         ::testing::Values("point2d", "point3d", "se2", "se3"));

// Another motion validator (here a subclass of OMPL's, which could check other states) is
// called, not reproduced.
class CountingValidator : public ob::DiscreteMotionValidator {
 public:
  using ob::DiscreteMotionValidator::DiscreteMotionValidator;
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    ++calls;
    return ob::DiscreteMotionValidator::checkMotion(s1, s2);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last) const override {
    ++calls;
    return ob::DiscreteMotionValidator::checkMotion(s1, s2, last);
  }
  mutable std::size_t calls = 0;
};

TEST(MotionChecker, CallsAnyOtherMotionValidator) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(12);
  auto problem = worlds::makeProblem("point3d");
  const auto si = problem.setup->getSpaceInformation();
  auto validator = std::make_shared<CountingValidator>(si);
  si->setMotionValidator(validator);
  problem.setup->setup();
  ASSERT_FALSE(MotionChecker(*si).reproducesValidator());
  const std::size_t before = validator->calls;
  expectSameAnswers(si, 100);
  EXPECT_GT(validator->calls, before + 200);
}

TEST(MotionChecker, StopsWhenTheTerminationConditionFires) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("point3d");
  problem.setup->setup();
  const auto si = problem.setup->getSpaceInformation();
  MotionChecker checker(*si);
  ob::ScopedState<> a(si->getStateSpace());
  ob::ScopedState<> b(si->getStateSpace());
  for (int k = 0; k < 3; ++k) {
    a[k] = 0.5;
    b[k] = 2.0;
  }
  std::uint64_t checks = 0;
  EXPECT_EQ(checker.checkChain(a.get(), b.get(), 4,
                               ob::PlannerTerminationCondition([] { return true; }), checks),
            ChainCheck::kStopped);
  EXPECT_EQ(checker.checkChain(a.get(), b.get(), 4, ob::plannerNonTerminatingCondition(), checks),
            ChainCheck::kValid);
}

}  // namespace
}  // namespace rope::geometric::detail
