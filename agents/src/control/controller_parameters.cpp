#include "bondline/agents/control/controller_parameters.hpp"

#include "bondline/core/parameter_loaders.hpp"

namespace bondline {
namespace loaders {

ControllerParameters readController(ParameterReader reader) {
  ControllerParameters d;
  ControllerParameters c;
  const NumberRule gain{"", {}, {}, 0.0, {}, {}, "gain per axis"};
  {
    ParameterReader p = reader.section("position", false, "position and velocity loops");
    c.position.position_gain = p.vector3("position_gain", NumberRule{"1/s", {}, {}, 0.0, {}, {}, "velocity per position error"}, d.position.position_gain);
    c.position.velocity_gain = p.vector3("velocity_gain", NumberRule{"1/s", {}, {}, 0.0, {}, {}, "acceleration per velocity error"}, d.position.velocity_gain);
    c.position.velocity_integral_gain = p.vector3("velocity_integral_gain", NumberRule{"1/s^2", {}, {}, 0.0, {}, {}, "integral of velocity error"}, d.position.velocity_integral_gain);
    c.position.velocity_derivative_gain = p.vector3("velocity_derivative_gain", gain, d.position.velocity_derivative_gain);
    c.position.max_horizontal_speed = p.number("max_horizontal_speed", positive("m/s", d.position.max_horizontal_speed, "velocity setpoint limit"));
    c.position.max_ascent_speed = p.number("max_ascent_speed", positive("m/s", d.position.max_ascent_speed, "climb limit"));
    c.position.max_descent_speed = p.number("max_descent_speed", positive("m/s", d.position.max_descent_speed, "sink limit"));
    c.position.max_horizontal_acceleration = p.number("max_horizontal_acceleration", positive("m/s^2", d.position.max_horizontal_acceleration, "acceleration limit"));
    c.position.max_vertical_acceleration = p.number("max_vertical_acceleration", positive("m/s^2", d.position.max_vertical_acceleration, "acceleration limit"));
    c.position.integral_limit = p.number("integral_limit", nonNegative("m/s^2", d.position.integral_limit, "anti-windup bound"));
    c.position.max_tilt = p.number("max_tilt", NumberRule{"rad", d.position.max_tilt, 0.0, {}, 1.2, {}, "tilt limit"});
    c.position.min_thrust_fraction = p.number("min_thrust_fraction", between("", d.position.min_thrust_fraction, 0.0, 1.0, "of maximum thrust"));
    c.position.max_thrust_fraction = p.number("max_thrust_fraction", NumberRule{"", d.position.max_thrust_fraction, 0.0, {}, 1.0, {}, "of maximum thrust"});
    if (c.position.min_thrust_fraction >= c.position.max_thrust_fraction) p.fail("min_thrust_fraction", "must be < max_thrust_fraction");
  }
  {
    ParameterReader a = reader.section("attitude", false, "attitude and body-rate loops");
    c.attitude.attitude_gain = a.vector3("attitude_gain", NumberRule{"1/s", {}, {}, 0.0, {}, {}, "rate per attitude error"}, d.attitude.attitude_gain);
    c.attitude.max_rate = a.vector3("max_rate", NumberRule{"rad/s", {}, 0.0, {}, {}, {}, "body rate limit"}, d.attitude.max_rate);
    c.attitude.rate_gain = a.vector3("rate_gain", NumberRule{"1/s", {}, {}, 0.0, {}, {}, "angular acceleration per rate error"}, d.attitude.rate_gain);
    c.attitude.rate_integral_gain = a.vector3("rate_integral_gain", NumberRule{"1/s^2", {}, {}, 0.0, {}, {}, "integral of rate error"}, d.attitude.rate_integral_gain);
    c.attitude.rate_derivative_gain = a.vector3("rate_derivative_gain", gain, d.attitude.rate_derivative_gain);
    c.attitude.rate_integral_limit = a.number("rate_integral_limit", nonNegative("rad/s^2", d.attitude.rate_integral_limit, "anti-windup bound"));
  }
  {
    ParameterReader j = reader.section("joint_servo", false, "arm joint position servos");
    c.joint_servo.proportional_gain = j.vector3("proportional_gain", NumberRule{"N m/rad", {}, {}, 0.0, {}, {}, "per joint"}, d.joint_servo.proportional_gain);
    c.joint_servo.integral_gain = j.vector3("integral_gain", NumberRule{"N m/(rad s)", {}, {}, 0.0, {}, {}, "per joint"}, d.joint_servo.integral_gain);
    c.joint_servo.derivative_gain = j.vector3("derivative_gain", NumberRule{"N m s/rad", {}, {}, 0.0, {}, {}, "per joint"}, d.joint_servo.derivative_gain);
    c.joint_servo.integral_limit = j.number("integral_limit", nonNegative("N m", d.joint_servo.integral_limit, "anti-windup bound"));
    c.joint_servo.gravity_feed_forward = j.boolean(
        "gravity_feed_forward", d.joint_servo.gravity_feed_forward,
        "add the arm's gravity torques (links, rod, mounted sensor) to the servos; off: the integrators carry them");
  }
  {
    ParameterReader r = reader.section("rates", false, "loop rates, scheduled on the vehicle clock");
    c.rates.rate_loop_hz = r.number("rate_loop_hz", between("Hz", d.rates.rate_loop_hz, 10.0, 2000.0, "body-rate loop"));
    c.rates.attitude_loop_hz = r.number("attitude_loop_hz", between("Hz", d.rates.attitude_loop_hz, 10.0, 2000.0, "attitude loop"));
    c.rates.position_loop_hz = r.number("position_loop_hz", between("Hz", d.rates.position_loop_hz, 5.0, 1000.0, "position and velocity loops"));
    c.rates.joint_servo_hz = r.number("joint_servo_hz", between("Hz", d.rates.joint_servo_hz, 10.0, 2000.0, "joint servos"));
  }
  {
    ParameterReader contact = reader.section("contact", false, "force measurement, impedance and adaptation");
    const ContactParameters dc;
    c.contact.max_press_depth_m = contact.number("max_press_depth_m", positive("m", dc.max_press_depth_m, "how far the commanded tool point may go past the planned contact point along the normal"));
    c.contact.payload_compensation = contact.boolean(
        "payload_compensation", dc.payload_compensation,
        "take the rod's and the mounted sensor's weight, at the tool's orientation, out of the F/T readings");
    {
      ParameterReader f = contact.section("force_filter", false, "F/T chain: median, lag, moving average");
      c.contact.force_filter.median_window = f.integer("median_window", NumberRule{"samples", 21, {}, 1, 64, {}, "median filter length"});
      c.contact.force_filter.lag_time_constant = f.number("lag_time_constant", nonNegative("s", dc.force_filter.lag_time_constant, "first-order lag"));
      c.contact.force_filter.moving_average_window = f.integer("moving_average_window", NumberRule{"samples", 10, {}, 1, 64, {}, "moving average length"});
    }
    {
      ParameterReader i = contact.section("impedance", false, "target impedance per world axis (eq. 10)");
      c.contact.impedance.mass = i.vector3("mass", NumberRule{"N s^2/m", {}, 0.0, {}, {}, {}, "M per axis"}, dc.impedance.mass);
      c.contact.impedance.damping = i.vector3("damping", NumberRule{"N s/m", {}, 0.0, {}, {}, {}, "B per axis"}, dc.impedance.damping);
      c.contact.impedance.stiffness = i.vector3("stiffness", NumberRule{"N/m", {}, 0.0, {}, {}, {}, "K per axis"}, dc.impedance.stiffness);
      c.contact.impedance.rate_hz = i.number("rate_hz", between("Hz", dc.impedance.rate_hz, 10.0, 1000.0, "impedance loop rate"));
    }
    {
      ParameterReader a = contact.section("adaptation", false, "stiffness adaptation (eqs. 16-17)");
      const AdaptationParameters& d = dc.adaptation;
      c.contact.adaptation.gamma1 = a.number("gamma1", nonNegative("m/(N s^3)", d.gamma1, "adaptation gain"));
      c.contact.adaptation.gamma2 = a.number("gamma2", nonNegative("m/(N s^2)", d.gamma2, "adaptation gain"));
      c.contact.adaptation.weight_proportional = a.number("weight_proportional", nonNegative("", d.weight_proportional, "Wp"));
      c.contact.adaptation.weight_derivative = a.number("weight_derivative", nonNegative("s", d.weight_derivative, "Wd"));
      c.contact.adaptation.initial_kappa = a.number("initial_kappa", nonNegative("m/N", d.initial_kappa, "kappa at contact"));
      c.contact.adaptation.min_reference_force = a.number("min_reference_force", positive("N", d.min_reference_force, "axes below this force reference do not adapt"));
      c.contact.adaptation.max_environment_stiffness = a.number("max_environment_stiffness", nonNegative("N/m", d.max_environment_stiffness, "stiffest surface the gain scaling must handle; 0 = paper's law unscaled"));
      ParameterReader ff = contact.section("feed_forward", false, "thrust feed-forward of the force reference with integral trim");
      c.contact.feed_forward.integral_gain = ff.number("integral_gain", nonNegative("1/s", dc.feed_forward.integral_gain, "trim rate per newton of force error; 0 = plain feed-forward"));
      c.contact.feed_forward.trim_limit = ff.number("trim_limit", between("", dc.feed_forward.trim_limit, 0.0, 2.0, "largest trim as a fraction of the force reference"));
      c.contact.adaptation.scheduled_loop_gain = a.number("scheduled_loop_gain", NumberRule{"", d.scheduled_loop_gain, 0.0, {}, 1.0, {}, "per-sample loop gain the scaling aims for"});
    }
  }
  return c;
}

}  // namespace loaders
}  // namespace bondline
