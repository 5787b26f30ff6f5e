#include "bondline/sim/spray_nozzle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bondline/core/units.hpp"

namespace bondline::sim {
namespace {

constexpr double kMaxSagitta = 2.5e-4;  // m: chord to arc, well under a paint cell
constexpr int kMaxChords = 64;

// A rotation whose x axis is `axis` (unit).
Quaternion frameAlong(const Vector3& axis) {
  return Quaternion::FromTwoVectors(Vector3::UnitX(), axis).normalized();
}

}  // namespace

SprayNozzle::SprayNozzle(const SprayerPayloadParameters& parameters, double gravity, std::uint64_t seed,
                         std::string_view stream_name)
    : parameters_(parameters),
      gravity_(0.0, 0.0, -gravity),
      nozzle_in_body_{parameters.nozzle_position, frameAlong(parameters.nozzle_direction.normalized())},
      random_(seed, stream_name),
      droplet_mass_(parameters.flow_rate / parameters.droplet_rate),
      cos_half_angle_(std::cos(parameters.cone_half_angle)),
      resin_mass_(parameters.resin_mass) {}

bool SprayNozzle::fly(const Vector3& start, const Vector3& velocity, const SceneRaycaster& scene, RayHit& hit,
                      double& flight_time) const {
  const double speed = velocity.norm();
  if (!(speed > 0.0)) return false;
  // The sagitta of an arc of duration tau is g tau^2 / 8.
  const double g = gravity_.norm();
  const double chord_time_limit = g > 0.0 ? std::sqrt(8.0 * kMaxSagitta / g) : std::numeric_limits<double>::infinity();
  const double nominal_time = parameters_.max_range / speed;
  const int chords = std::clamp(static_cast<int>(std::ceil(nominal_time / chord_time_limit)), 1, kMaxChords);
  const double tau = nominal_time / chords;
  double travelled = 0.0;
  double t = 0.0;
  Vector3 position = start;
  for (int k = 0; k < kMaxChords && travelled < parameters_.max_range; ++k) {
    const double t_next = t + tau;
    const Vector3 next = start + velocity * t_next + 0.5 * gravity_ * t_next * t_next;
    const Vector3 chord = next - position;
    const double length = chord.norm();
    if (length <= 0.0) break;
    const double usable = std::min(length, parameters_.max_range - travelled);
    if (auto found = scene.cast(position, chord / length, usable)) {
      hit = *found;
      flight_time = t + tau * found->distance / length;
      return true;
    }
    travelled += length;
    position = next;
    t = t_next;
  }
  return false;
}

SprayStepResult SprayNozzle::update(bool spray_on, const Pose& body_pose, const Vector3& linear_velocity,
                                    const Vector3& angular_velocity_body, double time_s, double dt,
                                    const SceneRaycaster& scene, PaintMap& paint) {
  SprayStepResult result;
  spraying_ = false;
  if (!spray_on || !(resin_mass_ > 0.0) || !(dt > 0.0) || !allFinite(body_pose.position) ||
      !allFinite(linear_velocity) || !allFinite(angular_velocity_body)) {
    droplet_budget_ = 0.0;
    return result;
  }
  droplet_budget_ += parameters_.droplet_rate * dt;
  const int droplets = static_cast<int>(std::floor(droplet_budget_));
  droplet_budget_ -= droplets;
  const Pose nozzle = nozzleInWorld(body_pose);
  const Vector3 lever_world = body_pose.orientation * parameters_.nozzle_position;
  const Vector3 nozzle_velocity = linear_velocity + (body_pose.orientation * angular_velocity_body).cross(lever_world);
  const Matrix3 axes = nozzle.orientation.toRotationMatrix();
  for (int i = 0; i < droplets && resin_mass_ > 0.0; ++i) {
    const double mass = std::min(droplet_mass_, resin_mass_);
    resin_mass_ -= mass;
    if (resin_mass_ < 1e-12) resin_mass_ = 0.0;
    result.emitted_kg += mass;
    ++result.droplets;
    // Uniform over the cap's solid angle: cos(theta) uniform in [cos(alpha), 1].
    const double cos_theta = 1.0 - random_.uniform(0.0, 1.0) * (1.0 - cos_half_angle_);
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    const double azimuth = random_.uniform(0.0, 2.0 * kPi);
    const Vector3 direction = axes * Vector3(cos_theta, sin_theta * std::cos(azimuth), sin_theta * std::sin(azimuth));
    // Emitted at a uniform instant within the step, from where the nozzle was then.
    const double age = random_.uniform(0.0, dt);
    const Vector3 start = nozzle.position - nozzle_velocity * age;
    const Vector3 velocity = parameters_.droplet_speed * direction + nozzle_velocity;
    RayHit hit;
    double flight_time = 0.0;
    if (fly(start, velocity, scene, hit, flight_time) && !hit.isGround()) {
      paint.deposit(hit.face, hit.face_point, mass, time_s - age + flight_time);
      result.deposited_kg += mass;
    } else {
      lost_mass_ += mass;
    }
  }
  emitted_mass_ += result.emitted_kg;
  spraying_ = result.emitted_kg > 0.0;
  return result;
}

}  // namespace bondline::sim
