// FixedVector (core/fixed_vector.hpp) and IkResult on top of it: elements are made only as they
// are added (the 32 solution slots of an IkResult cost nothing until used), copies copy what is
// in use, and nothing is leaked or destroyed twice.
#include "pickplace/core/fixed_vector.hpp"

#include <gtest/gtest.h>

#include <array>
#include <type_traits>

#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

/// Counts what is done to it; `value` says which one it is.
struct Tracked {
  static inline int constructed = 0, copied = 0, destroyed = 0;
  static void reset() { constructed = copied = destroyed = 0; }

  int value = -1;
  Tracked() { ++constructed; }
  explicit Tracked(int v) : value(v) { ++constructed; }
  Tracked(const Tracked& other) : value(other.value) {
    ++constructed;
    ++copied;
  }
  Tracked& operator=(const Tracked&) = delete;  // FixedVector never assigns over an element
  ~Tracked() { ++destroyed; }
};

TEST(FixedVector, MakesNoElementUntilOneIsAdded) {
  Tracked::reset();
  {
    FixedVector<Tracked, 32> v;
    EXPECT_EQ(Tracked::constructed, 0);
    EXPECT_TRUE(v.empty());
    EXPECT_EQ(v.capacity(), 32u);
  }
  EXPECT_EQ(Tracked::destroyed, 0);
}

TEST(FixedVector, AddsInPlaceInOrderUpToTheCapacity) {
  Tracked::reset();
  FixedVector<Tracked, 3> v;
  v.emplace_back(7);
  Tracked& filled = v.emplace_back();  // default-initialised, filled in place
  filled.value = 8;
  v.push_back(Tracked(9));
  EXPECT_TRUE(v.full());
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].value, 7);
  EXPECT_EQ(v[1].value, 8);
  EXPECT_EQ(v.back().value, 9);
  int sum = 0;
  for (const Tracked& t : v) sum += t.value;
  EXPECT_EQ(sum, 24);
  EXPECT_EQ(Tracked::constructed - Tracked::destroyed, 3);  // the temporary of push_back is gone
}

TEST(FixedVector, CopiesOnlyTheElementsInUse) {
  Tracked::reset();
  FixedVector<Tracked, 16> a;
  a.emplace_back(1);
  a.emplace_back(2);
  const FixedVector<Tracked, 16> b = a;
  EXPECT_EQ(Tracked::copied, 2);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[1].value, 2);
  FixedVector<Tracked, 16> c;
  c.emplace_back(5);
  c.emplace_back(6);
  c.emplace_back(7);
  c = b;  // the three are destroyed, the two copied
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].value, 1);
  EXPECT_EQ(Tracked::copied, 4);
  c = c;  // NOLINT: self-assignment keeps the elements
  EXPECT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].value, 2);
}

TEST(FixedVector, DestroysEveryElementOnce) {
  Tracked::reset();
  {
    FixedVector<Tracked, 8> v;
    for (int i = 0; i < 5; ++i) v.emplace_back(i);
    v.clear();
    EXPECT_EQ(Tracked::destroyed, 5);
    EXPECT_TRUE(v.empty());
    v.emplace_back(1);
  }
  EXPECT_EQ(Tracked::constructed, 6);
  EXPECT_EQ(Tracked::destroyed, 6);
}

TEST(IkResult, CopiesSolutionsAndDiagnostics) {
  static_assert(std::is_copy_constructible_v<IkResult> && std::is_copy_assignable_v<IkResult>);
  const RobotModel model = test::robot("seed6r");
  const IkSolver solver(model);
  JointVector q;
  q << 0.5, -0.3, 0.8, 1.0, -0.4, 2.5;
  const IkResult r = solver.solveAll(forwardKinematics(model, q), q);
  ASSERT_EQ(r.solutions.size(), 16u);
  IkResult copy;
  copy = r;
  const IkResult constructed = r;
  const std::array<const IkResult*, 2> copies = {&copy, &constructed};
  for (const IkResult* c : copies) {
    ASSERT_EQ(c->solutions.size(), r.solutions.size());
    for (size_t i = 0; i < r.solutions.size(); ++i) {
      EXPECT_EQ(c->solutions[i].q, r.solutions[i].q);
      EXPECT_EQ(c->solutions[i].branch, r.solutions[i].branch);
      EXPECT_EQ(c->solutions[i].within_limits, r.solutions[i].within_limits);
    }
    EXPECT_EQ(c->describe(), r.describe());
  }
  // A failure keeps its diagnostics through a copy.
  Pose far = Pose::Identity();
  far.translation() = Vector3(2, 0, 0);
  const IkResult miss = solver.solveAll(far, q);
  copy = miss;
  EXPECT_TRUE(copy.empty());
  EXPECT_EQ(copy.diagnostics.failure, IkFailure::OutOfReach);
  EXPECT_EQ(copy.diagnostics.reach_bound, ReachBound::TooFar);
  EXPECT_EQ(copy.diagnostics.out_of_reach_by, miss.diagnostics.out_of_reach_by);
  EXPECT_GT(copy.diagnostics.out_of_reach_by, 1.0);
  EXPECT_EQ(copy.describe(), miss.describe());
}

}  // namespace
}  // namespace pickplace
