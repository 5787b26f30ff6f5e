#pragma once
// Whether the sensor bonds (world_parameters.hpp, BondParameters): a pure
// function of what happens at the contact face over time, so it is tested
// without ODE. The simulated vehicle feeds it every step while it carries the
// sensor and asks it at release.
#include <optional>
#include <string>

#include "bondline/core/world_parameters.hpp"

namespace bondline::sim {

struct BondInputs {
  double time_s = 0.0;
  bool in_contact = false;          // the contact face touches a bridge face
  int face = -1;                    // which (SceneRaycaster face index)
  double painted_fraction = 0.0;    // of the contact face over paint
  std::optional<double> paint_first_deposit_s;  // earliest resin under the face
  double normal_force_n = 0.0;      // along the face normal, pressing positive
};

enum class BondState { none, curing, cured, formed, failed };
const char* bondStateName(BondState state);

struct BondRecord {
  BondState state = BondState::none;
  std::string reason;               // why it failed (or why it is not curing yet)
  int face = -1;
  std::optional<double> contact_start_s;  // first contact over paint
  double cure_elapsed_s = 0.0;      // force inside the window, over paint
  double interruption_s = 0.0;      // total out of contact or window since the cure began
  double painted_fraction = 0.0;    // at the last contact sample
  std::optional<double> release_s;
};

class BondMonitor {
 public:
  explicit BondMonitor(const BondParameters& parameters) : parameters_(parameters) {}
  void update(const BondInputs& inputs, double dt);
  // The end-effector lets go: formed if cured, failed with the reason otherwise.
  const BondRecord& release(double time_s);
  const BondRecord& record() const { return record_; }

 private:
  void failWith(std::string reason);
  BondParameters parameters_;
  BondRecord record_;
  int reason_percent_ = -1;  // the painted percentage record_.reason was last written for (state none)
};

}  // namespace bondline::sim
