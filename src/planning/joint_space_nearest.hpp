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

#include "pickplace/core/types.hpp"

namespace pickplace {

/// ompl::NearestNeighborsLinear with the Euclidean distance of the 6-joint RealVectorStateSpace
/// computed in place from a flat copy of the points: the same answers (RealVectorStateSpace::
/// distance's arithmetic, ties to the earlier element), without a call through std::function
/// and a virtual distance per element, which were a sixth of the search's instructions in the
/// shelf cell (docs/routing.md). `Element` points to something with a `state` member that is a
/// RealVectorStateSpace state of kDof values (RRT-Connect's Motion); nearestK and nearestR are
/// OMPL's, through the distance function set on it.
template <typename Element>
class JointSpaceNearest final : public ompl::NearestNeighborsLinear<Element> {
  using Base = ompl::NearestNeighborsLinear<Element>;

 public:
  void clear() override {
    Base::clear();
    points_.clear();
  }
  void add(const Element& element) override {
    Base::add(element);
    points_.push_back(pointOf(element));
  }
  void add(const std::vector<Element>& elements) override {
    for (const Element& e : elements) add(e);
  }
  bool remove(const Element& element) override {
    for (std::size_t i = this->data_.size(); i-- > 0;) {
      if (this->data_[i] != element) continue;
      this->data_.erase(this->data_.begin() + static_cast<long>(i));
      points_.erase(points_.begin() + static_cast<long>(i));
      return true;
    }
    return false;
  }
  Element nearest(const Element& element) const override {
    if (points_.empty()) return Base::nearest(element);  // OMPL's exception
    const Point query = pointOf(element);
    std::size_t best = 0;
    double best_squared = std::numeric_limits<double>::infinity();
    double best_distance = best_squared;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      double squared = 0;
      for (std::size_t k = 0; k < query.size(); ++k) {
        const double diff = points_[i][k] - query[k];
        squared += diff * diff;
      }
      // sqrt is monotone: only a smaller square can give a smaller distance, and only a
      // strictly smaller distance replaces the earlier element, as OMPL compares.
      if (squared < best_squared) {
        const double distance = std::sqrt(squared);
        if (distance < best_distance) best = i, best_distance = distance, best_squared = squared;
      }
    }
    return this->data_[best];
  }

 private:
  using Point = std::array<double, kDof>;
  static Point pointOf(const Element& element) {
    const double* values =
        element->state->template as<ompl::base::RealVectorStateSpace::StateType>()->values;
    Point p;
    std::copy(values, values + kDof, p.begin());
    return p;
  }
  std::vector<Point> points_;
};

}  // namespace pickplace
