#include "bondline/sim/bond_monitor.hpp"

#include <cstdio>

namespace bondline::sim {
namespace {

std::string formatSeconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", seconds);
  return text;
}

}  // namespace

const char* bondStateName(BondState state) {
  switch (state) {
    case BondState::none: return "none";
    case BondState::curing: return "curing";
    case BondState::cured: return "cured";
    case BondState::formed: return "formed";
    case BondState::failed: return "failed";
  }
  return "unknown";
}

void BondMonitor::failWith(std::string reason) {
  record_.state = BondState::failed;
  record_.reason = std::move(reason);
}

void BondMonitor::update(const BondInputs& inputs, double dt) {
  if (record_.state == BondState::failed || record_.state == BondState::formed || record_.release_s) return;
  const bool over_paint = inputs.in_contact && inputs.painted_fraction >= parameters_.required_overlap;
  if (inputs.in_contact) record_.painted_fraction = inputs.painted_fraction;
  if (record_.state == BondState::none) {
    if (!over_paint) {
      // Rebuilt only when its figure changes: in contact off the paint this
      // ran at every physics step (two to_string and four appends).
      const int painted_percent = static_cast<int>(100.0 * inputs.painted_fraction);
      if (inputs.in_contact && (painted_percent != reason_percent_ || record_.reason.empty())) {
        record_.reason = "contact face " + std::to_string(painted_percent) + " % over paint, needs " +
                         std::to_string(static_cast<int>(100.0 * parameters_.required_overlap)) + " %";
        reason_percent_ = painted_percent;
      }
      return;
    }
    record_.contact_start_s = inputs.time_s;
    record_.face = inputs.face;
    record_.reason.clear();
    if (inputs.paint_first_deposit_s &&
        inputs.time_s - *inputs.paint_first_deposit_s > parameters_.worklife_s) {
      failWith("contact began " + formatSeconds(inputs.time_s - *inputs.paint_first_deposit_s) +
               " after spraying, beyond the resin's worklife of " + formatSeconds(parameters_.worklife_s));
      return;
    }
    record_.state = BondState::curing;
  }
  if (record_.state != BondState::curing) return;  // cured: waits for the release
  const bool in_window = over_paint && inputs.face == record_.face &&
                         inputs.normal_force_n >= parameters_.force_min_n &&
                         inputs.normal_force_n <= parameters_.force_max_n;
  if (in_window) {
    record_.cure_elapsed_s += dt;
    if (record_.cure_elapsed_s >= parameters_.cure_s) record_.state = BondState::cured;
  } else {
    record_.interruption_s += dt;
    if (record_.interruption_s > parameters_.max_interruption_s) {
      char window[64];
      std::snprintf(window, sizeof window, "%.1f-%.1f N", parameters_.force_min_n, parameters_.force_max_n);
      failWith("out of contact or outside " + std::string(window) + " for " + formatSeconds(record_.interruption_s) +
               " during the cure (allowed " + formatSeconds(parameters_.max_interruption_s) + ")");
    }
  }
}

const BondRecord& BondMonitor::release(double time_s) {
  if (record_.release_s) return record_;
  record_.release_s = time_s;
  if (record_.state == BondState::cured) {
    record_.state = BondState::formed;
  } else if (record_.state == BondState::curing) {
    failWith("released after " + formatSeconds(record_.cure_elapsed_s) + " of the " + formatSeconds(parameters_.cure_s) +
             " cure");
  } else if (record_.state == BondState::none) {
    failWith(record_.reason.empty() ? "released without contact over paint" : "released with the " + record_.reason);
  }
  return record_;
}

}  // namespace bondline::sim
