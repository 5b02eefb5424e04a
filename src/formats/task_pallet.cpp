// A pallet: one task per slot of a rows x columns x layers grid along the place frame's axes.
#include <fmt/format.h>

#include "formats/task_reader.hpp"

namespace pickplace::task_reader {

std::vector<PickPlaceTask> expandPallet(const PickPlaceTask& task,
                                        const std::vector<std::string>& picks,
                                        const ReadPose& place, const Pattern& pallet,
                                        const std::string& name) {
  // The place pose in its frame: every slot is that pose moved by the slot's offset.
  const Pose X_FP = place.X_WF.inverse() * place.X_W;
  std::vector<PickPlaceTask> tasks;
  tasks.reserve(picks.size());
  size_t slot = 0;
  for (int layer = 0; layer < pallet.layers; ++layer) {
    for (int row = 0; row < pallet.rows; ++row) {
      for (int column = 0; column < pallet.columns; ++column, ++slot) {
        PickPlaceTask slot_task = task;
        slot_task.object = picks[slot];
        Pose X_slot = Pose::Identity();
        X_slot.translation() = pallet.offset(row, column, layer);
        slot_task.X_WG_place = place.X_WF * X_slot * X_FP;
        slot_task.name = name.empty() ? fmt::format("pick {}", slot_task.object)
                                      : fmt::format("{}, slot {}", name, slot + 1);
        tasks.push_back(std::move(slot_task));
      }
    }
  }
  return tasks;
}

}  // namespace pickplace::task_reader
