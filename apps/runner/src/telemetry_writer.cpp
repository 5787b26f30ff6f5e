#include "telemetry_writer.hpp"

#include <array>
#include <charconv>

#include "pressing_force.hpp"

namespace bondline::runner {

TelemetryWriter::TelemetryWriter(const std::string& path, const VehicleParameters& vehicle, double gravity)
    : file_(std::fopen(path.c_str(), "w")),
      has_arm_(vehicle.arm.has_value()),
      has_sprayer_(vehicle.sprayer.has_value()),
      arm_(vehicle.arm),
      gravity_(gravity) {
  if (!file_) return;
  std::fputs("t,phase,tracking,x,y,z,ref_x,ref_y,ref_z,roll,pitch,yaw,ref_yaw,vx,vy,vz,speed,thrust_n", file_);
  for (std::size_t i = 0; i < vehicle.airframe.rotors.size(); ++i) std::fprintf(file_, ",rotor%zu", i);
  std::fputs(",battery_soc,remaining_flight_time_s,energy_j,collisions", file_);
  if (has_arm_) {
    std::fputs(",q1,q2,q3,ft_fx,ft_fy,ft_fz,ft_world_fx,ft_world_fy,ft_world_fz"
               ",f_ref_x,f_ref_y,f_ref_z,f_meas_x,f_meas_y,f_meas_z,f_true_x,f_true_y,f_true_z,kappa_normal,kappa_tangent1,"
               "kappa_tangent2,in_contact,tool_touching,face_x,face_y,face_z",
               file_);
  }
  if (has_sprayer_) std::fputs(",spraying", file_);
  std::fputs("\n", file_);
}

TelemetryWriter::~TelemetryWriter() {
  if (file_) std::fclose(file_);
}

namespace {

// One CSV line built with std::to_chars, which the standard defines to give
// exactly what printf gives for the same precision and style ("%.5f", "%.4g"),
// at a fraction of glibc printf's cost (printf was ~7 % of a fly run).
class CsvLine {
 public:
  void fixed(double value, int precision) {
    separate();
    end_ = std::to_chars(end_, limit(), value, std::chars_format::fixed, precision).ptr;
  }
  void general(double value, int precision) {
    separate();
    end_ = std::to_chars(end_, limit(), value, std::chars_format::general, precision).ptr;
  }
  void integer(int value) {
    separate();
    end_ = std::to_chars(end_, limit(), value).ptr;
  }
  void text(const char* value) {
    separate();
    for (; *value != '\0' && end_ < limit(); ++value) *end_++ = *value;
  }
  void fixed(const Vector3& value, int precision) {
    for (int i = 0; i < 3; ++i) fixed(value[i], precision);
  }
  void writeTo(std::FILE* file) {
    *end_++ = '\n';
    std::fwrite(buffer_.data(), 1, static_cast<std::size_t>(end_ - buffer_.data()), file);
  }

 private:
  void separate() {
    if (end_ != buffer_.data()) *end_++ = ',';
  }
  // A field is at most ~330 characters (a huge fixed-point double); a line
  // never comes near this, and to_chars stops at the limit rather than overrun.
  char* limit() { return buffer_.data() + buffer_.size() - 1; }
  // Not zeroed: only what was written, up to end_, is ever read (zeroing was 8 KiB per row).
  std::array<char, 8192> buffer_;
  char* end_ = buffer_.data();
};

}  // namespace

void TelemetryWriter::write(double time_s, const std::string& phase, const skills::SkillAgent& agent,
                            const sim::VehicleTruth& truth) {
  if (!file_) return;
  const EulerAngles euler = eulerFromQuaternion(truth.pose.orientation);
  const flight::FlightCommand& command = agent.lastTick().command;
  const auto& setpoint = command.setpoint;
  const Vector3& v = truth.linear_velocity;
  CsvLine line;
  line.fixed(time_s, 3);
  line.text(phase.c_str());
  line.integer(command.tracking ? 1 : 0);
  line.fixed(truth.pose.position, 5);
  line.fixed(setpoint.translation.position, 5);
  line.fixed(euler.roll, 5);
  line.fixed(euler.pitch, 5);
  line.fixed(euler.yaw, 5);
  line.fixed(setpoint.yaw, 5);
  line.fixed(v, 4);
  line.fixed(v.norm(), 4);
  line.fixed(agent.controlStack().thrustAttitude().thrust, 3);
  for (const double speed : truth.rotor_speeds) line.fixed(speed, 1);
  line.fixed(truth.battery.state_of_charge, 5);
  line.fixed(truth.battery.remaining_flight_time_s, 1);
  line.fixed(truth.energy_used_j, 1);
  line.integer(truth.collisions);
  if (has_arm_) {
    line.fixed(truth.joint_positions, 5);
    line.fixed(truth.force_torque.force_tool, 4);
    line.fixed(truth.force_torque.force_world, 4);
    const skills::ContactSession* session = agent.executor().contactSession();
    const Vector3 reference =
        session ? Vector3(session->force_n * session->motion.geometry().inward) : Vector3(Vector3::Zero());
    line.fixed(reference, 4);
    line.fixed(agent.executor().filteredForce(), 4);
    line.fixed(pressingForce(truth, toolWeightNewtons(*arm_, truth, gravity_)), 4);
    const Vector3 kappa = session ? session->motion.kappa() : Vector3(Vector3::Zero());
    for (int i = 0; i < 3; ++i) line.general(kappa[i], 4);
    line.integer(agent.executor().inContact() ? 1 : 0);
    line.integer(truth.tool_in_contact ? 1 : 0);
    line.fixed(truth.contact_face.position, 5);
  }
  if (has_sprayer_) line.integer(truth.spraying ? 1 : 0);
  line.writeTo(file_);
}

}  // namespace bondline::runner
