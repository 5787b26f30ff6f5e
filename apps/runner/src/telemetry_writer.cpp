#include "telemetry_writer.hpp"

namespace bondline::runner {

TelemetryWriter::TelemetryWriter(const std::string& path, bool has_arm, bool has_contact, std::size_t rotor_count,
                                 double tool_weight_n)
    : file_(std::fopen(path.c_str(), "w")), has_arm_(has_arm), has_contact_(has_contact), tool_weight_n_(tool_weight_n) {
  if (!file_) return;
  std::fputs("t,phase,tracking,x,y,z,ref_x,ref_y,ref_z,roll,pitch,yaw,ref_yaw,vx,vy,vz,speed,thrust_n", file_);
  for (std::size_t i = 0; i < rotor_count; ++i) std::fprintf(file_, ",rotor%zu", i);
  std::fputs(",battery_soc,remaining_flight_time_s,energy_j,collisions", file_);
  if (has_arm_) std::fputs(",q1,q2,q3,ft_fx,ft_fy,ft_fz,ft_world_fx,ft_world_fy,ft_world_fz", file_);
  if (has_contact_) {
    std::fputs(",f_ref_x,f_ref_y,f_ref_z,f_meas_x,f_meas_y,f_meas_z,f_true_x,f_true_y,f_true_z,kappa_normal,kappa_tangent1,kappa_tangent2,"
               "in_contact,tool_touching,face_x,face_y,face_z",
               file_);
  }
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
  const Vector3& r = setpoint.translation.position;
  const Vector3& v = truth.linear_velocity;
  std::fprintf(file_, "%.3f,%s,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.3f", time_s,
               agent.phaseName(), agent.lastCommand().tracking ? 1 : 0, p.x(), p.y(), p.z(), r.x(), r.y(), r.z(), euler.roll, euler.pitch,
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
  if (has_contact_) {
    const contact::ContactMission& mission = *agent.contactMission();
    const Vector3& reference = mission.forceReference();
    const Vector3& measured = mission.measuredForce();
    const Vector3 pressing = pressingForce(truth, tool_weight_n_);
    const Vector3 kappa = mission.kappa();
    std::fprintf(file_, ",%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4g,%.4g,%.4g,%d,%d,%.5f,%.5f,%.5f", reference.x(),
                 reference.y(), reference.z(), measured.x(), measured.y(), measured.z(), pressing.x(), pressing.y(),
                 pressing.z(), kappa.x(), kappa.y(), kappa.z(), mission.inContact() ? 1 : 0,
                 truth.tool_in_contact ? 1 : 0, truth.contact_face.position.x(), truth.contact_face.position.y(),
                 truth.contact_face.position.z());
  }
  std::fputs("\n", file_);
}

Vector3 pressingForce(const sim::VehicleTruth& truth, double tool_weight_n) {
  // The arm's force on the tool, less what holds the tool up: what the tool
  // presses on the surface with (tool accelerations neglected).
  return truth.force_torque.force_world - Vector3(0.0, 0.0, tool_weight_n);
}

}  // namespace bondline::runner
