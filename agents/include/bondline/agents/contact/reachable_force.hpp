#pragma once
// The largest pressing force a manipulator can hold on a face (issue 14,
// item 2): a static balance of the whole vehicle pressed on the surface.
//
// Pressing F along the face's inward normal n (its angle above the horizontal
// is the face angle), the surface pushes back with -F n, gravity pulls m g
// down and the wind pushes away from the surface with drag D, so the thrust
// vector must be  T = m g z + F n + D h  (h: horizontal toward the face).
// Four things bound F:
//   tilt     the thrust's angle from the vertical, within the position
//            controller's max_tilt less a reserve for gusts;
//   thrust   |T| within max_thrust_fraction of what the rotors can give;
//   rotors   the moment of -F n about the centre of mass (the tool is on top
//            of the vehicle, reaching forward) must come from the rotors'
//            differential thrust, each rotor within 0..its maximum;
//   joints   the arm's static joint torques (tool force and the payload's
//            weight through the arm at the pose the agent presses with),
//            within each servo's maximum torque.
// The arm's pose is the optimal pose q* for the face angle (what the contact
// skill flies); the wind is the steady speed plus two gust standard deviations.
#include <string>

#include "bondline/agents/control/controller_parameters.hpp"
#include "bondline/core/arm_kinematics.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/core/world_parameters.hpp"

namespace bondline::contact {

struct ReachableForceMargins {
  double tilt_fraction = 0.85;    // of max_tilt: the rest rejects gusts
  double rotor_fraction = 0.85;   // of each rotor's thrust range kept for attitude control
  double joint_fraction = 0.85;   // of each servo's maximum torque
  double gust_sigmas = 2.0;       // gust standard deviations added to the steady wind
  double force_cap_n = 100.0;     // the search's upper end
};

struct ReachableForce {
  double max_force_n = 0.0;
  // What binds at max_force_n: "tilt", "thrust", "rotors", "joint 1".."joint 3",
  // "none" (the cap), or "hover" (nothing is reachable: the vehicle cannot
  // even hold itself at the face in this wind).
  std::string limit;
  double tilt_rad = 0.0;  // the thrust's tilt at max_force_n
};

// `face_angle_rad`: the outward normal's angle below the horizontal (0 a
// wall, pi/2 a face looking straight down). Manipulators only (needs an arm).
ReachableForce reachablePressingForce(const VehicleParameters& vehicle, const ControllerParameters& controller,
                                      double gravity, double face_angle_rad, const WindParameters& wind,
                                      const ReachableForceMargins& margins = {});
// The same with the arm's kinematics given: `kinematics` must be built from
// vehicle.arm (the sensor on it included). Its optimal poses are cached per
// face angle, so a caller that checks many missions keeps one per arm: a
// fresh one spends ~5 ms on q* (a 241 x 241 grid of sines and cosines).
ReachableForce reachablePressingForce(const VehicleParameters& vehicle, const ArmKinematics& kinematics,
                                      const ControllerParameters& controller, double gravity, double face_angle_rad,
                                      const WindParameters& wind, const ReachableForceMargins& margins = {});

}  // namespace bondline::contact
