#pragma once
// A general chain (URDF) written as modified DH rows, base and tool: the same TCP pose at every
// joint value, so the closed form (which reads DH-built models in the base and flange frames)
// solves a URDF arm as it solves its DH file. Solver selection stays with the geometry.
#include "pickplace/core/error.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// The chain's modified DH rows at q = 0 (z_i along axis i, x_i along the common normal), with
/// X_WB and X_FT taking the rest, checked by FK at seeded random joint values (1e-9); the same
/// joint values, names and limits. An error says why not (a prismatic joint, a failed check).
/// A DH model comes back as it is.
Result<RobotModel> dhModelOfChain(const RobotModel& model);

/// The model the closed-form solvers read: the model itself when written as DH, else its DH
/// rows (dhModelOfChain). Its base and tool frames differ from the model's for a general chain:
/// solve in its frames, use the joint values.
Result<RobotModel> closedFormModel(const RobotModel& model);

}  // namespace pickplace
