// The router's nearest-neighbour search against OMPL's linear one it replaces: the same element
// for every query (the same distances, ties to the earlier element), before and after removals.
#include "planning/joint_space_nearest.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "test_helpers.hpp"

namespace pickplace {
namespace {

namespace ob = ompl::base;

/// What RRT-Connect keeps in its trees, as far as the search reads it.
struct Motion {
  ob::State* state = nullptr;
};

TEST(JointSpaceNearest, AgreesWithOmplsLinearSearch) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(kDof);
  ob::RealVectorBounds bounds(kDof);
  bounds.setLow(-4);
  bounds.setHigh(4);
  space->setBounds(bounds);
  std::mt19937_64 rng(1225);
  std::uniform_real_distribution<double> u(-4, 4);
  std::uniform_int_distribution<int> lattice(-2, 2);
  std::vector<std::unique_ptr<Motion>> motions;
  auto make = [&](bool on_lattice) {
    auto m = std::make_unique<Motion>();
    m->state = space->allocState();
    double* values = m->state->as<ob::RealVectorStateSpace::StateType>()->values;
    // Points of a coarse lattice: many exact ties of distance, and repeated points.
    for (int k = 0; k < kDof; ++k) values[k] = on_lattice ? 0.5 * lattice(rng) : u(rng);
    motions.push_back(std::move(m));
    return motions.back().get();
  };
  int ties = 0, queries = 0;
  for (int trial = 0; trial < test::caseCount(200); ++trial) {
    const bool on_lattice = trial % 2 == 1;
    ompl::NearestNeighborsLinear<Motion*> reference;
    JointSpaceNearest<Motion*> ours;
    reference.setDistanceFunction(
        [&](const Motion* a, const Motion* b) { return space->distance(a->state, b->state); });
    ours.setDistanceFunction(reference.getDistanceFunction());
    const int size = 1 + static_cast<int>(rng() % 300);
    std::vector<Motion*> added;
    for (int i = 0; i < size; ++i) {
      Motion* m = make(on_lattice);
      reference.add(m);
      ours.add(m);
      added.push_back(m);
    }
    for (int round = 0; round < 2; ++round) {
      ASSERT_EQ(ours.size(), reference.size());
      for (int q = 0; q < 50; ++q) {
        Motion* query = make(on_lattice);
        Motion* want = reference.nearest(query);
        ASSERT_EQ(ours.nearest(query), want) << trial;
        ++queries;
        // A tie: another element as near as the one both chose.
        for (Motion* m : added) {
          if (m != want && space->distance(m->state, query->state) ==
                               space->distance(want->state, query->state)) {
            ++ties;
            break;
          }
        }
      }
      // Then without a third of them (RRT-Connect never removes; the interface does).
      for (size_t i = 0; i < added.size(); i += 3) {
        ASSERT_EQ(ours.remove(added[i]), reference.remove(added[i]));
      }
      ASSERT_FALSE(ours.remove(make(on_lattice)));
    }
    ours.clear();
    EXPECT_EQ(ours.size(), 0u);
    EXPECT_THROW(ours.nearest(added.front()), ompl::Exception);
  }
  for (auto& m : motions) space->freeState(m->state);
  EXPECT_GT(ties, queries / 10);  // the tie rule is exercised
}

}  // namespace
}  // namespace pickplace
