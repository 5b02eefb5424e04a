#include "pickplace/robot/controller_convention.hpp"

namespace pickplace {

JointVector ControllerConvention::toController(const JointVector& q) const {
  return rateToController(q) + zero;
}

JointVector ControllerConvention::rateToController(const JointVector& qd) const {
  JointVector out;
  for (int i = 0; i < kDof; ++i) out[i] = sign[static_cast<size_t>(i)] * qd[i];
  return out;
}

}  // namespace pickplace
