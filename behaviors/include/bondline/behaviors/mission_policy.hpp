#pragma once
// The policy figures the mission machine plans and supervises with, validated
// before a mission exists, every problem with the field it belongs to. The
// mission itself (what one mission is asked to do) is core's MissionSpec
// (core/mission_spec.hpp), shared with the loader and the API.
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "bondline/core/field_issue.hpp"
#include "bondline/core/mission_spec.hpp"

namespace bondline::behaviors {

// Figures the machine plans and supervises with. The defaults suit the
// reference bridge; a deployment tunes them once, not per mission.
struct MissionPolicy {
  // Preflight: a vehicle is healthy when its latest state is at most
  // state_freshness_s old; each vehicle's remaining flight time must cover its
  // estimated share of the mission times (1 + battery_margin).
  double preflight_timeout_s = 10.0;
  double state_freshness_s = 2.0;
  double battery_margin = 0.25;
  double cruise_speed_mps = 1.5;  // for estimates only
  double take_off_estimate_s = 8.0;
  double land_estimate_s = 10.0;
  double search_estimate_s = 20.0;
  double approach_estimate_s = 30.0;
  double contact_estimate_s = 15.0;
  double detach_estimate_s = 10.0;

  // Geometry (hints override the standoffs).
  double spray_standoff_m = 1.5;
  double detect_standoff_m = 2.0;
  double clear_distance_m = 3.0;   // the sprayer backs off this far along the normal when done
  double return_altitude_m = 3.0;  // home hover: this far above the take-off spot
  // Lowest height above the ground (z = 0) the sprayer's clear point may have:
  // under a low face looking down, backing off along the normal would fly it
  // into the ground, so it stops this high (or at its spray standoff, if lower).
  double min_altitude_m = 1.0;

  // Detection: a locked detection counts when it lies within max_blob_offset_m of
  // the site target and its normal within max_blob_normal_error_rad of the site's;
  // the lock holds after lock_detections of them agree within lock_tolerance_m.
  double search_timeout_s = 60.0;
  double lock_timeout_s = 15.0;
  int lock_detections = 3;
  double lock_tolerance_m = 0.03;
  double max_blob_offset_m = 1.0;
  double max_blob_normal_error_rad = 0.5;

  // Deadlines of single skills.
  double take_off_timeout_s = 30.0;
  double transit_timeout_s = 120.0;
  double spray_timeout_margin_s = 30.0;  // on top of the spray duration
  double approach_timeout_s = 120.0;
  double contact_timeout_s = 60.0;
  double detach_timeout_s = 60.0;

  // Cure supervision.
  double cure_margin_s = 30.0;      // deadline = cure start + cure_s + margin + time out of contact
  double contact_debounce_s = 0.5;  // in_contact false this long during the hold = contact lost
  int max_recoveries = 3;
  // An approach that could not be planned or flown, or a contact that found no
  // surface where the blob was (or pressed its whole depth limit without the
  // force): the manipulator backs off to the detect standoff, finds the blob
  // again and tries once more, this many times, while the resin's worklife lasts.
  // Off by default: over the envelope study, 2 retries mounted no more sensors
  // (the retreat from a failed press did not settle in 41 of 200 trials, the
  // vehicle jammed against the face) and let 4 more bad bonds end completed
  // (docs/BENCHMARKS.md, "The envelope study").
  int contact_retries = 0;
  double max_out_of_contact_s = 30.0;  // in total over the cure

  // The resin's cure window, from the world's resin (world.bond) by whoever
  // builds the orchestrator; not a mission_policy key. The hardener starts to
  // cure at the first touch of the resin: from then until the detach, the
  // time the manipulator's wrist sensor reads the pressing force outside
  // [force_min_n, force_max_n] (a touch that bounced, a press that sagged or
  // overshot, a tool off the surface) adds up, and past
  // max_interruption_s the cure is spoiled: the mission fails, the sensor
  // kept, instead of releasing it onto a bond that cannot hold. Infinite: no
  // resin given, no check. During the hold the agent counts that time itself
  // (the window goes on the hold goal); the glued face off the locked blob
  // (less than required_overlap over it) counts too, and the detach keeps a
  // sensor it would release there. required_overlap 0: no placement verdict.
  struct ResinWindow {
    double force_min_n = 0.0;
    double force_max_n = std::numeric_limits<double>::infinity();
    double max_interruption_s = std::numeric_limits<double>::infinity();
    double required_overlap = 0.0;
  };
  ResinWindow resin;
};

std::vector<FieldIssue> validateMissionPolicy(const MissionPolicy& policy);
// The resin's window for a mission's snapshot (an infinite bound is null).
nlohmann::json toJson(const MissionPolicy::ResinWindow& resin);
[[nodiscard]] std::vector<FieldIssue> resinWindowFromJson(const nlohmann::json& json, MissionPolicy::ResinWindow& resin);
nlohmann::json toJson(const MissionPolicy& policy);
// Fields not given keep their defaults; unknown fields are errors.
[[nodiscard]] std::vector<FieldIssue> missionPolicyFromJson(const nlohmann::json& json, MissionPolicy& policy);

}  // namespace bondline::behaviors
