#pragma once
// How an agent carries out its skills: speeds, distances and tolerances.
// Defaults are the contact task's (scenario_parameters.hpp) and the reference
// planner limits (docs/REFERENCE_PARAMETERS.md, "Trajectory planning").
namespace bondline {

struct FlightSkillParameters {
  double takeoff_altitude = 2.0;     // m above the start, when the goal gives none
  double cruise_speed = 1.5;         // m/s
  double cruise_acceleration = 1.0;  // m/s^2
  double vertical_speed = 0.8;       // m/s
  double settle_radius = 0.15;       // m: a go-to counts as arrived inside this ...
  double settle_speed = 0.2;         // m/s ... moving slower than this
  double settle_timeout_s = 10.0;    // s after the segment ends before it fails
};

struct ContactSkillParameters {
  double standoff_m = 0.5;            // m between the contact face and the surface before contact
  double approach_speed = 0.1;        // m/s along the normal
  double slow_distance_m = 0.05;      // m before the expected surface where the approach slows ...
  double slow_factor = 0.25;          // ... to this fraction of its speed
  double overshoot_m = 0.15;          // m past the expected surface before giving up
  double contact_threshold_n = 0.5;   // N along the normal that counts as contact
  double force_ramp_s = 0.5;          // s to raise or lower the force reference
  double settle_s = 2.0;              // s at the standoff before zeroing the F/T sensor
  double force_tolerance = 0.1;       // fraction of the reference: contact is settled inside it ...
  double force_settled_s = 1.0;       // ... for this long
  double contact_lost_s = 0.3;        // s below the threshold that counts as contact lost
  double retract_m = 0.6;             // m backed off along the normal on detach
  double beta = 0.5;                  // share of the correction flown by the UAV (eqs. 3-4)
  // The agent's patience: a contact or hold goal that ended with the tool on
  // the surface and no orchestrator there this long after (agent clock) is
  // followed by a detach the agent starts on its own (the failsafe).
  double unattended_margin_s = 10.0;
};

struct ApproachSkillParameters {
  double linear_speed = 0.5;          // m/s per axis (x, y); z gets vertical_speed
  double vertical_speed = 0.35;       // m/s
  double linear_acceleration = 0.6;   // m/s^2 (x, y)
  double vertical_acceleration = 0.4; // m/s^2
  double yaw_rate = 0.5;              // rad/s
  double yaw_acceleration = 0.3;      // rad/s^2
  double joint_rate = 0.5;            // rad/s
  double joint_acceleration = 0.5;    // rad/s^2
  bool model_correction = true;       // rehearse on a simulated copy and correct (section 5.3)
  double settle_s = 1.0;              // s holding the standoff after the trajectory ends
  // s from the request of a plan to its use, in simulation: the on-board
  // computer's time for TOPP-RA and the two rehearsals (about 0.1 s on a
  // desktop core, some times that on a flight computer). The vehicle holds meanwhile.
  double planning_latency_s = 0.5;
};

struct SurveySkillParameters {
  double half_width_m = 0.4;          // m each side of the hint along the surface
  double speed = 0.25;                // m/s along the pass
  double acceleration = 0.3;          // m/s^2
  double min_standoff_m = 1.0;        // m: the pass keeps the camera at least this far off
  double max_standoff_m = 2.5;        // m ... and at most this far
};

struct SkillParameters {
  FlightSkillParameters flight;
  SurveySkillParameters survey;
  ContactSkillParameters contact;
  ApproachSkillParameters approach;
};

class ParameterReader;

namespace loaders {
// The `skills` section of a vehicle (every problem goes to the reader's errors).
SkillParameters readSkills(ParameterReader reader);
}  // namespace loaders

}  // namespace bondline
