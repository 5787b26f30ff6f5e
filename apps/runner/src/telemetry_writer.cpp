#include "telemetry_writer.hpp"

#include <limits>

namespace bondline::runner {

TelemetryWriter::TelemetryWriter(const std::string& path, bool has_arm, std::size_t rotor_count)
    : file_(std::fopen(path.c_str(), "w")), has_arm_(has_arm) {
  if (!file_) return;
  std::fputs("t,phase,x,y,z,ref_x,ref_y,ref_z,roll,pitch,yaw,ref_yaw,vx,vy,vz,speed,thrust_n", file_);
  for (std::size_t i = 0; i < rotor_count; ++i) std::fprintf(file_, ",rotor%zu", i);
  std::fputs(",battery_soc,remaining_flight_time_s,energy_j,collisions", file_);
  if (has_arm_) std::fputs(",q1,q2,q3,ft_fx,ft_fy,ft_fz,ft_world_fx,ft_world_fy,ft_world_fz", file_);
  std::fputs("\n", file_);
}

TelemetryWriter::~TelemetryWriter() {
  if (file_) std::fclose(file_);
}

void TelemetryWriter::write(double time_s, const VehicleAgent& agent, const sim::VehicleTruth& truth) {
  if (!file_) return;
  const EulerAngles euler = eulerFromQuaternion(truth.pose.orientation);
  const auto& setpoint = agent.lastCommand().setpoint;
  const Vector3& p = truth.pose.position;
  // Off-reference phases (on the ground, landing into it) get no reference, so
  // plots and post-processing do not read a setpoint that nobody flies.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vector3 r = agent.lastCommand().tracking ? setpoint.translation.position : Vector3(nan, nan, nan);
  const Vector3& v = truth.linear_velocity;
  std::fprintf(file_, "%.3f,%s,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.3f", time_s,
               flight::toString(agent.phase()), p.x(), p.y(), p.z(), r.x(), r.y(), r.z(), euler.roll, euler.pitch,
               euler.yaw, setpoint.yaw, v.x(), v.y(), v.z(), v.norm(), agent.controlStack().thrustAttitude().thrust);
  for (const double speed : truth.rotor_speeds) std::fprintf(file_, ",%.1f", speed);
  std::fprintf(file_, ",%.5f,%.1f,%.1f,%d", truth.battery.state_of_charge, truth.battery.remaining_flight_time_s,
               truth.energy_used_j, truth.collisions);
  if (has_arm_) {
    const Vector3& q = truth.joint_positions;
    const Vector3& f = truth.force_torque.force_tool;
    const Vector3& fw = truth.force_torque.force_world;
    std::fprintf(file_, ",%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", q.x(), q.y(), q.z(), f.x(), f.y(), f.z(),
                 fw.x(), fw.y(), fw.z());
  }
  std::fputs("\n", file_);
}

}  // namespace bondline::runner
