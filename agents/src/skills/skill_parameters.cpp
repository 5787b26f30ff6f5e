#include "bondline/agents/skills/skill_parameters.hpp"

#include "bondline/core/parameter_loaders.hpp"

namespace bondline::loaders {
namespace {

FlightSkillParameters readFlightSkills(ParameterReader reader) {
  const FlightSkillParameters d;
  FlightSkillParameters p;
  p.takeoff_altitude = reader.number("takeoff_altitude", between("m", d.takeoff_altitude, 0.5, 50.0, "take-off height when the goal gives none"));
  p.cruise_speed = reader.number("cruise_speed", between("m/s", d.cruise_speed, 0.05, 10.0, "go-to speed when the goal gives none"));
  p.cruise_acceleration = reader.number("cruise_acceleration", between("m/s^2", d.cruise_acceleration, 0.05, 5.0, "go-to acceleration"));
  p.vertical_speed = reader.number("vertical_speed", between("m/s", d.vertical_speed, 0.05, 3.0, "take-off and landing speed"));
  p.settle_radius = reader.number("settle_radius", between("m", d.settle_radius, 0.01, 2.0, "a go-to has arrived inside this distance"));
  p.settle_speed = reader.number("settle_speed", between("m/s", d.settle_speed, 0.01, 2.0, "and moving slower than this"));
  p.settle_timeout_s = reader.number("settle_timeout_s", between("s", d.settle_timeout_s, 0.5, 120.0, "after the segment, before a go-to fails"));
  return p;
}

ContactSkillParameters readContactSkills(ParameterReader reader) {
  const ContactSkillParameters d;
  ContactSkillParameters p;
  p.standoff_m = reader.number("standoff_m", between("m", d.standoff_m, 0.1, 3.0, "contact face to surface before contact"));
  p.approach_speed = reader.number("approach_speed", between("m/s", d.approach_speed, 0.01, 1.0, "speed along the normal"));
  p.slow_distance_m = reader.number("slow_distance_m", between("m", d.slow_distance_m, 0.0, 1.0, "the approach slows this far before the expected surface"));
  p.slow_factor = reader.number("slow_factor", between("", d.slow_factor, 0.05, 1.0, "fraction of the approach speed there"));
  p.overshoot_m = reader.number("overshoot_m", between("m", d.overshoot_m, 0.0, 1.0, "past the expected surface before contact fails"));
  p.contact_threshold_n = reader.number("contact_threshold_n", between("N", d.contact_threshold_n, 0.05, 20.0, "normal force that counts as contact"));
  p.force_ramp_s = reader.number("force_ramp_s", between("s", d.force_ramp_s, 0.0, 10.0, "ramp of the force reference up and down"));
  p.settle_s = reader.number("settle_s", between("s", d.settle_s, 0.0, 30.0, "still at the standoff before the F/T zero"));
  p.force_tolerance = reader.number("force_tolerance", between("", d.force_tolerance, 0.01, 0.5, "contact settles within this fraction of the reference"));
  p.force_settled_s = reader.number("force_settled_s", between("s", d.force_settled_s, 0.0, 30.0, "for this long"));
  p.contact_lost_s = reader.number("contact_lost_s", between("s", d.contact_lost_s, 0.01, 10.0, "below the threshold this long is contact lost"));
  p.retract_m = reader.number("retract_m", between("m", d.retract_m, 0.05, 3.0, "backed off along the normal on detach"));
  p.beta = reader.number("beta", between("", d.beta, 0.0, 1.0, "share of the correction flown by the UAV (eqs. 3-4)"));
  p.unattended_margin_s = reader.number(
      "unattended_margin_s",
      between("s", d.unattended_margin_s, 1.0, 600.0,
              "after a contact or hold ends on the surface with no orchestrator, the agent detaches on its own this late"));
  return p;
}

ApproachSkillParameters readApproachSkills(ParameterReader reader) {
  const ApproachSkillParameters d;
  ApproachSkillParameters p;
  p.linear_speed = reader.number("linear_speed", between("m/s", d.linear_speed, 0.05, 5.0, "TOPP-RA limit on x and y"));
  p.vertical_speed = reader.number("vertical_speed", between("m/s", d.vertical_speed, 0.05, 3.0, "TOPP-RA limit on z"));
  p.linear_acceleration = reader.number("linear_acceleration", between("m/s^2", d.linear_acceleration, 0.05, 5.0, "TOPP-RA limit on x and y"));
  p.vertical_acceleration = reader.number("vertical_acceleration", between("m/s^2", d.vertical_acceleration, 0.05, 5.0, "TOPP-RA limit on z"));
  p.yaw_rate = reader.number("yaw_rate", between("rad/s", d.yaw_rate, 0.05, 3.0, "TOPP-RA limit on yaw"));
  p.yaw_acceleration = reader.number("yaw_acceleration", between("rad/s^2", d.yaw_acceleration, 0.05, 5.0, "TOPP-RA limit on yaw"));
  p.joint_rate = reader.number("joint_rate", between("rad/s", d.joint_rate, 0.05, 5.0, "TOPP-RA limit on q1..q3"));
  p.joint_acceleration = reader.number("joint_acceleration", between("rad/s^2", d.joint_acceleration, 0.05, 10.0, "TOPP-RA limit on q1..q3"));
  p.model_correction = reader.boolean("model_correction", d.model_correction, "rehearse on a simulated copy and correct the joints (section 5.3)");
  p.settle_s = reader.number("settle_s", between("s", d.settle_s, 0.0, 30.0, "hold at the standoff after the trajectory"));
  p.planning_latency_s = reader.number(
      "planning_latency_s", between("s", d.planning_latency_s, 0.0, 10.0,
                                    "simulated computing time of the approach plan; the vehicle holds meanwhile"));
  return p;
}

SurveySkillParameters readSurveySkills(ParameterReader reader) {
  const SurveySkillParameters d;
  SurveySkillParameters p;
  p.half_width_m = reader.number("half_width_m", between("m", d.half_width_m, 0.0, 5.0, "pass width each side of the hint"));
  p.speed = reader.number("speed", between("m/s", d.speed, 0.02, 2.0, "speed along the pass"));
  p.acceleration = reader.number("acceleration", between("m/s^2", d.acceleration, 0.05, 3.0, "acceleration along the pass"));
  p.min_standoff_m = reader.number("min_standoff_m", between("m", d.min_standoff_m, 0.3, 10.0, "closest camera distance to the surface"));
  p.max_standoff_m = reader.number("max_standoff_m", between("m", d.max_standoff_m, 0.3, 10.0, "farthest camera distance to the surface"));
  if (p.max_standoff_m < p.min_standoff_m) reader.fail("max_standoff_m", "must be >= min_standoff_m");
  return p;
}

}  // namespace

SkillParameters readSkills(ParameterReader reader) {
  SkillParameters skills;
  skills.flight = readFlightSkills(reader.section("flight", false, "take-off, go-to, hover and landing"));
  skills.survey = readSurveySkills(reader.section("survey", false, "the camera pass that searches for the resin"));
  skills.contact = readContactSkills(reader.section("contact", false, "contact, hold and detach"));
  skills.approach = readApproachSkills(reader.section("approach", false, "the planned approach to the standoff"));
  if (skills.contact.slow_distance_m >= skills.contact.standoff_m) {
    reader.fail("contact.slow_distance_m", "must be below contact.standoff_m");
  }
  return skills;
}

}  // namespace bondline::loaders
