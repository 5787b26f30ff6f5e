#pragma once
// Outer loops of the PX4-style cascade: position error to a velocity setpoint,
// then velocity error (PID) to an acceleration setpoint. World frame throughout.
#include <cstring>

#include "bondline/agents/control/control_status.hpp"
#include "bondline/agents/control/controller_parameters.hpp"

namespace bondline::control {

struct TranslationalState {
  Vector3 position = Vector3::Zero();
  Vector3 velocity = Vector3::Zero();
};

struct TranslationalSetpoint {
  Vector3 position = Vector3::Zero();
  Vector3 velocity = Vector3::Zero();      // feed-forward
  Vector3 acceleration = Vector3::Zero();  // feed-forward
};

class PositionController {
 public:
  explicit PositionController(const PositionControlParameters& parameters) : parameters_(parameters) {}
  // Returns the velocity setpoint (feed-forward plus correction), within the speed limits.
  Result<Vector3, ControlCode> update(const TranslationalState& state, const TranslationalSetpoint& setpoint) const;

 private:
  PositionControlParameters parameters_;
};

class VelocityController {
 public:
  explicit VelocityController(const PositionControlParameters& parameters) : parameters_(parameters) {}
  // Returns the acceleration setpoint, within the acceleration limits.
  Result<Vector3, ControlCode> update(const Vector3& velocity, const Vector3& velocity_setpoint,
                                      const Vector3& acceleration_feedforward, double dt);
  void reset();
  const Vector3& integral() const { return integral_; }
  // In contact the surface holds the vehicle back along its normal: a position
  // error there is the force, not a disturbance, and integrating it would push
  // ever harder. Zero direction: integrate on every axis (the default).
  // The agent sets it every tick, nearly always to the last value (zero in
  // free flight): the same bits give the same direction, so only a change is
  // validated and normalised again.
  void freezeIntegralAlong(const Vector3& direction) {
    if (std::memcmp(direction.data(), frozen_input_.data(), sizeof(double) * 3) != 0) setFrozenDirection(direction);
  }

 private:
  PositionControlParameters parameters_;
  Vector3 integral_ = Vector3::Zero();
  void setFrozenDirection(const Vector3& direction);
  Vector3 frozen_input_ = Vector3::Zero();  // what freezeIntegralAlong was last given
  Vector3 frozen_direction_ = Vector3::Zero();
  Vector3 previous_error_ = Vector3::Zero();
  Vector3 filtered_error_rate_ = Vector3::Zero();
  bool has_previous_ = false;
};

}  // namespace bondline::control
