#include "bondline/core/vehicle_parameters.hpp"

#include <cmath>

#include "bondline/core/units.hpp"
#include "bondline/core/parameter_loaders.hpp"

namespace bondline {

double VehicleParameters::totalMass() const {
  double mass = airframe.mass;
  if (arm) {
    mass += arm->link1_mass + arm->link2_mass + arm->link3_mass + arm->tool_mass + arm->sensor.mass_kg;
  }
  if (sprayer) mass += sprayer->canister_mass + sprayer->resin_mass;
  return mass;
}

Vector3 VehicleParameters::modelInertia() const {
  Vector3 inertia = airframe.inertia_diagonal;
  if (!arm) return inertia;
  const auto addPoint = [&](double mass, const Vector3& position) {
    inertia.x() += mass * (position.y() * position.y() + position.z() * position.z());
    inertia.y() += mass * (position.x() * position.x() + position.z() * position.z());
    inertia.z() += mass * (position.x() * position.x() + position.y() * position.y());
  };
  // The arm moves in the body x-z plane; angles turn body x towards body z.
  const auto direction = [](double angle) { return Vector3(std::cos(angle), 0.0, std::sin(angle)); };
  Vector3 joint = arm->mount_position + Vector3(arm->base_offset, 0.0, 0.0);
  const double lengths[3] = {arm->link1_length, arm->link2_length, arm->link3_length};
  const double masses[3] = {arm->link1_mass, arm->link2_mass, arm->link3_mass};
  double angle = 0.0;
  for (int i = 0; i < 3; ++i) {
    angle += arm->home_pose[i];
    addPoint(masses[i], joint + 0.5 * lengths[i] * direction(angle));
    joint += lengths[i] * direction(angle);
  }
  addPoint(arm->tool_mass, joint + 0.5 * arm->tool_length * direction(angle));
  // The sensor's centre of mass, from its glued face at the tip (tool x along
  // the last link, tool z the arm plane's other axis: the arm turns about -y).
  const Vector3 from_face = arm->sensor.centreOfMassFromFace();
  const Vector3 normal_in_plane(-std::sin(angle), 0.0, std::cos(angle));
  addPoint(arm->sensor.mass_kg, joint + (arm->tool_length + arm->sensor.thickness() + from_face.x()) * direction(angle) +
                                    from_face.z() * normal_in_plane + Vector3(0.0, from_face.y(), 0.0));
  return inertia;
}

std::string toString(VehicleType type) { return type == VehicleType::manipulator ? "manipulator" : "sprayer"; }

std::vector<RotorParameters> makeRotorLayout(const std::string& layout, int rotor_count, double arm_length) {
  std::vector<RotorParameters> rotors;
  const double offset = layout == "x" ? kPi / rotor_count : 0.0;
  for (int i = 0; i < rotor_count; ++i) {
    const double angle = offset + 2.0 * kPi * i / rotor_count;
    rotors.push_back(RotorParameters{Vector3(arm_length * std::cos(angle), arm_length * std::sin(angle), 0.0),
                                     i % 2 == 0 ? 1 : -1});
  }
  return rotors;
}

namespace loaders {
namespace {

AirframeParameters readAirframe(ParameterReader reader) {
  AirframeParameters defaults;
  AirframeParameters airframe;
  airframe.mass = reader.number("mass", positive("kg", defaults.mass, "airframe mass without arm or payload"));
  airframe.inertia_diagonal = reader.vector3(
      "inertia", NumberRule{"kg m^2", {}, 0.0, {}, {}, {}, "principal moments of inertia (x, y, z)"},
      defaults.inertia_diagonal);
  const std::string layout = reader.text("layout", "plus", {"plus", "x"}, "rotor arrangement");
  const int rotor_count = reader.integer(
      "rotor_count", NumberRule{"", 4, {}, 4, 12, {}, "number of rotors (even: spins alternate)"});
  const double arm_length =
      reader.number("arm_length", positive("m", 0.314, "distance from the centre to each rotor"));
  if (rotor_count % 2 != 0) reader.fail("rotor_count", "must be even, got " + std::to_string(rotor_count));
  airframe.rotors = makeRotorLayout(layout, rotor_count, arm_length);
  airframe.thrust_constant =
      reader.number("thrust_constant", positive("N/(rad/s)^2", defaults.thrust_constant, "thrust = k * speed^2"));
  airframe.moment_constant = reader.number(
      "moment_constant", positive("m", defaults.moment_constant, "rotor drag torque = this * thrust"));
  airframe.motor_time_constant_up = reader.number(
      "motor_time_constant_up", positive("s", defaults.motor_time_constant_up, "first-order lag, speeding up"));
  airframe.motor_time_constant_down = reader.number(
      "motor_time_constant_down", positive("s", defaults.motor_time_constant_down, "first-order lag, slowing"));
  airframe.max_rotor_speed =
      reader.number("max_rotor_speed", positive("rad/s", defaults.max_rotor_speed, "rotor speed saturation"));
  airframe.min_rotor_speed = reader.number(
      "min_rotor_speed", nonNegative("rad/s", defaults.min_rotor_speed, "idle speed while armed and flying"));
  if (airframe.min_rotor_speed >= airframe.max_rotor_speed) {
    reader.fail("min_rotor_speed", "must be < max_rotor_speed");
  }
  airframe.rotor_drag_coefficient = reader.number(
      "rotor_drag_coefficient",
      nonNegative("N s/m per rad/s", defaults.rotor_drag_coefficient, "induced drag against air-relative velocity"));
  airframe.rotor_radius = reader.number("rotor_radius", positive("m", defaults.rotor_radius, "propeller radius"));
  airframe.linear_drag = reader.vector3(
      "linear_drag", NumberRule{"N s/m", {}, {}, 0.0, {}, {}, "body drag per axis against air-relative velocity"},
      defaults.linear_drag);
  airframe.body_size = reader.vector3("body_size", NumberRule{"m", {}, 0.0, {}, {}, {}, "collision box extents"},
                                      defaults.body_size);
  airframe.landing_gear_height = reader.number(
      "landing_gear_height", positive("m", defaults.landing_gear_height, "body origin height above the feet"));
  return airframe;
}

ArmParameters readArm(ParameterReader reader, const SensorCatalog& sensors) {
  ArmParameters defaults;
  ArmParameters arm;
  arm.mount_position = reader.vector3("mount_position",
                                      NumberRule{"m", {}, {}, {}, {}, {}, "arm mount on the body (body frame)"},
                                      defaults.mount_position);
  arm.base_offset =
      reader.number("base_offset", nonNegative("m", defaults.base_offset, "mount to joint 1 along body x (forward)"));
  arm.link1_length = reader.number("link1_length", positive("m", defaults.link1_length, "joint 1 to joint 2"));
  arm.link2_length = reader.number("link2_length", positive("m", defaults.link2_length, "joint 2 to joint 3"));
  arm.link3_length = reader.number("link3_length", positive("m", defaults.link3_length, "joint 3 to the flange"));
  arm.tool_length = reader.number("tool_length", positive("m", defaults.tool_length, "rod from F/T to payload"));
  arm.link1_mass = reader.number("link1_mass", positive("kg", defaults.link1_mass, "link 1 with its servo"));
  arm.link2_mass = reader.number("link2_mass", positive("kg", defaults.link2_mass, "link 2 with its servo"));
  arm.link3_mass = reader.number("link3_mass", positive("kg", defaults.link3_mass, "link 3 with the F/T sensor"));
  arm.tool_mass = reader.number("tool_mass", positive("kg", defaults.tool_mass, "the rod"));
  // The sensor is a catalog entry now, with its housing and glued face.
  for (const char* key : {"payload_mass", "payload_thickness", "payload_width"}) {
    reader.moved(key, "sensors.<name> (mass_kg, size_m, centre_of_mass_m, contact_face) and arm.sensor: <name>");
  }
  const std::string sensor = reader.text("sensor", defaults.sensor.name, {},
                                         "the sensor on the rod at the start (a sensor catalog name, `sensors`)");
  if (const SensorPayload* found = sensors.find(sensor)) {
    arm.sensor = *found;
  } else {
    reader.fail("sensor", "unknown sensor '" + sensor + "' (known: " + sensors.names() + ")");
  }
  const NumberRule limit_rule{"rad", {}, {}, -kPi, kPi, {}, "joint limits"};
  arm.joint_lower_limits = reader.vector3("joint_lower_limits", limit_rule, defaults.joint_lower_limits);
  arm.joint_upper_limits = reader.vector3("joint_upper_limits", limit_rule, defaults.joint_upper_limits);
  arm.home_pose = reader.vector3("home_pose", NumberRule{"rad", {}, {}, -kPi, kPi, {}, "joints while flying"},
                                 defaults.home_pose);
  arm.joint_max_torque = reader.vector3(
      "joint_max_torque", NumberRule{"N m", {}, 0.0, {}, {}, {}, "servo torque limit"}, defaults.joint_max_torque);
  arm.joint_viscous_friction =
      reader.vector3("joint_viscous_friction", NumberRule{"N m s/rad", {}, {}, 0.0, {}, {}, "joint friction"},
                     defaults.joint_viscous_friction);
  arm.joint_armature = reader.vector3(
      "joint_armature", NumberRule{"kg m^2", {}, {}, 0.0, {}, {}, "servo rotor inertia reflected through the gearbox"},
      defaults.joint_armature);
  for (int i = 0; i < 3; ++i) {
    if (arm.joint_lower_limits[i] >= arm.joint_upper_limits[i]) {
      reader.fail("joint_lower_limits", "joint " + std::to_string(i + 1) + " lower limit must be below the upper");
    }
    if (arm.home_pose[i] < arm.joint_lower_limits[i] || arm.home_pose[i] > arm.joint_upper_limits[i]) {
      reader.fail("home_pose", "joint " + std::to_string(i + 1) + " is outside its limits");
    }
  }
  return arm;
}

SprayerPayloadParameters readSprayer(ParameterReader reader) {
  SprayerPayloadParameters defaults;
  SprayerPayloadParameters sprayer;
  sprayer.canister_mass =
      reader.number("canister_mass", positive("kg", defaults.canister_mass, "empty resin canister and nozzle"));
  sprayer.resin_mass = reader.number("resin_mass", nonNegative("kg", defaults.resin_mass, "resin when full"));
  sprayer.nozzle_position = reader.vector3(
      "nozzle_position", NumberRule{"m", {}, {}, {}, {}, {}, "nozzle in the body frame"}, defaults.nozzle_position);
  const Vector3 direction = reader.vector3(
      "nozzle_direction", NumberRule{"", {}, {}, -1e3, 1e3, {}, "spray axis in the body frame (normalised)"},
      defaults.nozzle_direction);
  if (direction.norm() < 1e-6) {
    reader.fail("nozzle_direction", "must not be the zero vector");
  } else {
    sprayer.nozzle_direction = direction.normalized();
  }
  sprayer.cone_half_angle = reader.number(
      "cone_half_angle", NumberRule{"rad", defaults.cone_half_angle, 0.0, {}, 0.8, {}, "half-angle of the spray cone"});
  sprayer.flow_rate = reader.number("flow_rate", positive("kg/s", defaults.flow_rate, "resin flow while spraying"));
  sprayer.droplet_rate = reader.number(
      "droplet_rate", NumberRule{"1/s", defaults.droplet_rate, {}, 100.0, 1e6, {}, "droplets simulated per second"});
  sprayer.droplet_speed = reader.number(
      "droplet_speed", between("m/s", defaults.droplet_speed, 1.0, 200.0, "exit speed relative to the nozzle"));
  sprayer.max_range =
      reader.number("max_range", between("m", defaults.max_range, 0.05, 20.0, "flight path after which resin is lost"));
  sprayer.paint_color_srgb = reader.vector3(
      "paint_color", NumberRule{"sRGB 0..255", {}, {}, 0.0, 255.0, {}, "resin colour as the camera sees it"},
      defaults.paint_color_srgb);
  sprayer.resin_density =
      reader.number("resin_density", between("kg/m^3", defaults.resin_density, 100.0, 5000.0, "mass to film thickness"));
  sprayer.hiding_thickness = reader.number(
      "hiding_thickness", NumberRule{"m", defaults.hiding_thickness, 0.0, {}, 0.01, {},
                                     "film hiding 63 % of the surface: coverage = 1 - exp(-t / this)"});
  sprayer.paint_cell_size = reader.number(
      "paint_cell_size", between("m", defaults.paint_cell_size, 0.0005, 0.05, "side of a paint map cell"));
  return sprayer;
}

BatteryParameters readBattery(ParameterReader reader) {
  BatteryParameters defaults;
  BatteryParameters battery;
  battery.capacity_wh = reader.number(
      "capacity_wh", nonNegative("W h", defaults.capacity_wh, "usable energy; 0 = sized for hover_endurance_s"));
  battery.hover_endurance_s = reader.number(
      "hover_endurance_s", positive("s", defaults.hover_endurance_s, "hover time of a full battery (capacity 0)"));
  battery.propulsion_efficiency = reader.number(
      "propulsion_efficiency",
      NumberRule{"", defaults.propulsion_efficiency, 0.0, {}, 1.0, {}, "shaft power / electrical power"});
  battery.avionics_power_w =
      reader.number("avionics_power_w", nonNegative("W", defaults.avionics_power_w, "constant electrical load"));
  return battery;
}

SensorParameters readSensors(ParameterReader reader) {
  SensorParameters d;
  SensorParameters s;
  const auto rate = [&](std::string_view key, double value, std::string_view what) {
    return reader.number(key, between("Hz", value, 1.0, 10000.0, what));
  };
  const auto noise = [&](std::string_view key, std::string_view unit, double value, std::string_view what) {
    return reader.number(key, nonNegative(unit, value, what));
  };
  s.imu_rate_hz = rate("imu_rate_hz", d.imu_rate_hz, "IMU sample rate");
  s.gyro_noise = noise("gyro_noise", "rad/s", d.gyro_noise, "gyro noise, standard deviation");
  s.accelerometer_noise = noise("accelerometer_noise", "m/s^2", d.accelerometer_noise, "accelerometer noise");
  s.odometry_rate_hz = rate("odometry_rate_hz", d.odometry_rate_hz, "odometry (pose and twist) rate");
  s.odometry_position_noise = noise("odometry_position_noise", "m", d.odometry_position_noise, "position noise");
  s.odometry_velocity_noise = noise("odometry_velocity_noise", "m/s", d.odometry_velocity_noise, "velocity noise");
  s.odometry_attitude_noise = noise("odometry_attitude_noise", "rad", d.odometry_attitude_noise, "attitude noise");
  s.encoder_rate_hz = rate("encoder_rate_hz", d.encoder_rate_hz, "joint encoder rate");
  s.encoder_noise = noise("encoder_noise", "rad", d.encoder_noise, "joint angle noise");
  s.force_torque_rate_hz = rate("force_torque_rate_hz", d.force_torque_rate_hz, "F/T sensor rate");
  s.force_noise = noise("force_noise", "N", d.force_noise, "F/T force noise per axis");
  s.torque_noise = noise("torque_noise", "N m", d.torque_noise, "F/T torque noise per axis");
  return s;
}

}  // namespace

VehicleParameters readVehicle(ParameterReader& reader, const std::string& id, const SensorCatalog& sensors) {
  VehicleParameters vehicle;
  vehicle.id = id;
  const std::string type = reader.text("type", std::nullopt, {"manipulator", "sprayer"}, "what the vehicle carries");
  vehicle.type = type == "sprayer" ? VehicleType::sprayer : VehicleType::manipulator;
  vehicle.airframe = readAirframe(reader.section("airframe", false, "multirotor airframe"));
  if (vehicle.type == VehicleType::manipulator) {
    vehicle.arm = readArm(reader.section("arm", false, "3-DoF arm, rod tool and sensor payload (manipulator)"), sensors);
  } else if (reader.has("arm")) {
    reader.fail("arm", "only a manipulator carries an arm");
  }
  if (vehicle.type == VehicleType::sprayer) {
    vehicle.sprayer = readSprayer(reader.section("sprayer", false, "resin canister and nozzle (sprayer)"));
  } else if (reader.has("sprayer")) {
    reader.fail("sprayer", "only a sprayer carries a canister");
  }
  // Every manipulator carries the camera; a sprayer only when its file gives one.
  if (vehicle.type == VehicleType::manipulator || reader.has("camera")) {
    vehicle.camera = readCamera(reader.section("camera", false, "RGB-D camera (manipulator; optional on a sprayer)"));
  }
  vehicle.battery = readBattery(reader.section("battery", false, "flight battery"));
  vehicle.sensors = readSensors(reader.section("sensors", false, "sensor rates and noise"));
  return vehicle;
}

}  // namespace loaders
}  // namespace bondline
