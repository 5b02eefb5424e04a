#pragma once
// OMPL's linear nearest-neighbour search over joint-space states with the distance computed in
// place (internal to the router, planning/joint_path.cpp).
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "pickplace/core/types.hpp"

namespace pickplace {

/// ompl::NearestNeighborsLinear with the Euclidean distance of the 6-joint RealVectorStateSpace
/// computed in place from a copy of the points, joint by joint: the same answers
/// (RealVectorStateSpace:: distance's arithmetic, ties to the earlier element), without a call
/// through std::function and a virtual distance per element, which were a sixth of the search's
/// instructions in the shelf cell (docs/routing.md). `Element` points to something with a `state`
/// member that is a RealVectorStateSpace state of kDof values (RRT-Connect's Motion); nearestK and
/// nearestR are OMPL's, through the distance function set on it.
static_assert(kDof == 6, "JointSpaceNearest sums six joints");

template <typename Element>
class JointSpaceNearest final : public ompl::NearestNeighborsLinear<Element> {
  using Base = ompl::NearestNeighborsLinear<Element>;

 public:
  void clear() override {
    Base::clear();
    for (std::vector<double>& c : coordinates_) c.clear();
  }
  void add(const Element& element) override {
    Base::add(element);
    const double* values = valuesOf(element);
    for (std::size_t k = 0; k < coordinates_.size(); ++k) coordinates_[k].push_back(values[k]);
  }
  void add(const std::vector<Element>& elements) override {
    for (const Element& e : elements) add(e);
  }
  bool remove(const Element& element) override {
    for (std::size_t i = this->data_.size(); i-- > 0;) {
      if (this->data_[i] != element) continue;
      this->data_.erase(this->data_.begin() + static_cast<long>(i));
      for (std::vector<double>& c : coordinates_) c.erase(c.begin() + static_cast<long>(i));
      return true;
    }
    return false;
  }
  Element nearest(const Element& element) const override {
    const std::size_t n = this->data_.size();
    if (n == 0) return Base::nearest(element);  // OMPL's exception
    const double* query = valuesOf(element);
    // The squares of the distances, the joints summed in OMPL's order (so each is the same
    // number as RealVectorStateSpace::distance squares), a joint at a time over every point
    // (the coordinates are kept joint by joint): whole columns at once.
    squared_.resize(n);
    using Column = Eigen::Map<const Eigen::ArrayXd>;
    Eigen::Map<Eigen::ArrayXd> sum(squared_.data(), static_cast<Eigen::Index>(n));
    auto term = [&](std::size_t k) {
      return (Column(coordinates_[k].data(), static_cast<Eigen::Index>(n)) - query[k]).square();
    };
    sum = term(0) + term(1) + term(2) + term(3) + term(4) + term(5);
    std::size_t best = 0;
    double best_squared = std::numeric_limits<double>::infinity();
    double best_distance = best_squared;
    for (std::size_t i = 0; i < n; ++i) {
      // sqrt is monotone: only a smaller square can give a smaller distance, and only a
      // strictly smaller distance replaces the earlier element, as OMPL compares.
      if (squared_[i] < best_squared) {
        const double distance = std::sqrt(squared_[i]);
        if (distance < best_distance)
          best = i, best_distance = distance, best_squared = squared_[i];
      }
    }
    return this->data_[best];
  }

 private:
  static const double* valuesOf(const Element& element) {
    return element->state->template as<ompl::base::RealVectorStateSpace::StateType>()->values;
  }
  std::array<std::vector<double>, kDof> coordinates_;  ///< per joint, the points' values
  mutable std::vector<double> squared_;                ///< nearest()'s scratch
};

}  // namespace pickplace
