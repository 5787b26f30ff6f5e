#include "mission_telemetry.hpp"

namespace bondline::runner {

MissionTelemetry::MissionTelemetry(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (!file_) return;
  std::fputs("t,phase,tracking,x,y,z,ref_x,ref_y,ref_z,force_n,filtered_force_n,in_contact,spraying,state_of_charge,q1,q2,q3,pitch\n",
             file_);
}

MissionTelemetry::~MissionTelemetry() {
  if (file_) std::fclose(file_);
}

void MissionTelemetry::write(double time_s, const skills::SkillAgent& agent, const sim::VehicleTruth& truth) {
  if (!file_) return;
  const flight::RouteCommand& command = agent.lastTick().command;
  const Vector3& reference = command.setpoint.translation.position;
  const Vector3 filtered = agent.executor().filteredForce();
  const double pitch = eulerFromQuaternion(truth.pose.orientation).pitch;
  std::fprintf(file_, "%.3f,%s,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%d,%d,%.5f,%.4f,%.4f,%.4f,%.4f\n", time_s,
               skillKindName(agent.executor().activeKind()), command.tracking ? 1 : 0, truth.pose.position.x(),
               truth.pose.position.y(), truth.pose.position.z(), reference.x(), reference.y(), reference.z(),
               truth.force_torque.force_tool.x(), filtered.norm(), truth.tool_in_contact ? 1 : 0,
               truth.spraying ? 1 : 0, truth.battery.state_of_charge, truth.joint_positions.x(), truth.joint_positions.y(),
               truth.joint_positions.z(), pitch);
}

}  // namespace bondline::runner
