#include "bondline/core/arm_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bondline/core/units.hpp"

namespace bondline {
namespace {

Vector2 unit(double angle) { return Vector2(std::cos(angle), std::sin(angle)); }

constexpr int kGridSamples = 241;     // per joint for the global search
constexpr int kClosestSamples = 721;  // joint-1 samples for the closest-reachable search

}  // namespace

ArmKinematics::ArmKinematics(const ArmParameters& arm)
    : arm_(arm), a1_(arm.link1_length), a2_(arm.link2_length), reach_(arm.endEffectorReach()) {}

Vector2 ArmKinematics::wristPosition(const Vector3& q) const { return a1_ * unit(q[0]) + a2_ * unit(q[0] + q[1]); }

Vector2 ArmKinematics::endEffectorPosition(const Vector3& q) const {
  return wristPosition(q) + reach_ * unit(approachAngle(q));
}

Pose ArmKinematics::baseInBody() const {
  return Pose{arm_.mount_position + Vector3(arm_.base_offset, 0.0, 0.0),
              Quaternion(Eigen::AngleAxisd(kPi / 2, Vector3::UnitX()))};
}

Pose ArmKinematics::endEffectorInBody(const Vector3& q) const {
  const Vector2 p = endEffectorPosition(q);
  // The tool frame turns about body -y by the approach angle (x forward at 0).
  return Pose{baseInBody().transformPoint(Vector3(p.x(), p.y(), 0.0)), endEffectorOrientationInBody(q)};
}

Pose ArmKinematics::endEffectorInWorld(const Pose& body_in_world, const Vector3& q) const {
  return body_in_world.compose(endEffectorInBody(q));
}

Matrix2 ArmKinematics::reducedJacobian(double q1, double q2) const {
  const double s1 = std::sin(q1), c1 = std::cos(q1);
  const double s12 = std::sin(q1 + q2), c12 = std::cos(q1 + q2);
  Matrix2 jacobian;
  jacobian << -a1_ * s1 - a2_ * s12, -a2_ * s12, a1_ * c1 + a2_ * c12, a2_ * c12;
  return jacobian;
}

bool ArmKinematics::withinLimits(const Vector3& q, double tolerance) const {
  for (int i = 0; i < 3; ++i) {
    if (q[i] < arm_.joint_lower_limits[i] - tolerance || q[i] > arm_.joint_upper_limits[i] + tolerance) return false;
  }
  return true;
}

bool ArmKinematics::feasible(double q1, double q2, double approach_angle) const {
  return withinLimits(Vector3(q1, q2, approach_angle - q1 - q2));
}

double ArmKinematics::limitMeasure(double q1, double q2) const {
  double measure = 1.0;
  const double q[2] = {q1, q2};
  for (int i = 0; i < 2; ++i) {
    const double lo = arm_.joint_lower_limits[i];
    const double hi = arm_.joint_upper_limits[i];
    const double half = 0.5 * (hi - lo);
    measure *= std::max(0.0, (q[i] - lo) * (hi - q[i])) / (half * half);
  }
  return measure;
}

ArmKinematics::Normalisation ArmKinematics::normalisation(double approach_angle, GridTerms* terms) const {
  Normalisation result{0.0, 0.0};
  if (terms) terms->assign(static_cast<std::size_t>(kGridSamples) * kGridSamples, GridTerm{});
  const Vector3& lo = arm_.joint_lower_limits;
  const Vector3& hi = arm_.joint_upper_limits;
  for (int i = 0; i < kGridSamples; ++i) {
    const double q1 = lo[0] + (hi[0] - lo[0]) * i / (kGridSamples - 1);
    for (int j = 0; j < kGridSamples; ++j) {
      const double q2 = lo[1] + (hi[1] - lo[1]) * j / (kGridSamples - 1);
      if (!feasible(q1, q2, approach_angle)) continue;
      const double determinant = reducedJacobian(q1, q2).determinant();
      const double reach = endEffectorPosition(Vector3(q1, q2, approach_angle - q1 - q2)).squaredNorm();
      result.max_dexterity = std::max(result.max_dexterity, determinant * determinant);
      result.max_reach = std::max(result.max_reach, reach);
      if (terms) (*terms)[static_cast<std::size_t>(i) * kGridSamples + j] = GridTerm{true, determinant, reach};
    }
  }
  if (result.max_dexterity <= 0.0) result.max_dexterity = 1.0;
  if (result.max_reach <= 0.0) result.max_reach = 1.0;
  return result;
}

double ArmKinematics::manifold(double q1, double q2, double approach_angle, const Normalisation& n) const {
  if (!feasible(q1, q2, approach_angle)) return 0.0;
  const double determinant = reducedJacobian(q1, q2).determinant();
  const double reach = endEffectorPosition(Vector3(q1, q2, approach_angle - q1 - q2)).squaredNorm();
  return (determinant * determinant / n.max_dexterity) * (reach / n.max_reach) * limitMeasure(q1, q2);
}

ManipulabilityMeasures ArmKinematics::measures(const Vector3& q) const {
  return measures(q, normalisation(approachAngle(q)));
}

ManipulabilityMeasures ArmKinematics::measures(const Vector3& q, const Normalisation& n) const {
  const double determinant = reducedJacobian(q[0], q[1]).determinant();
  ManipulabilityMeasures result;
  result.dexterity = determinant * determinant / n.max_dexterity;
  result.reach = endEffectorPosition(q).squaredNorm() / n.max_reach;
  result.limits = limitMeasure(q[0], q[1]);
  result.manifold = withinLimits(q) ? result.dexterity * result.reach * result.limits : 0.0;
  return result;
}

OptimalArmPose ArmKinematics::optimalPose(double approach_angle) const {
  const long long key = std::llround(approach_angle * 1e6);
  {
    const std::lock_guard<std::mutex> lock(cache_mutex_);
    const auto found = cache_.find(key);
    if (found != cache_.end()) return found->second;
  }
  // The grid's determinants and reaches, kept from the normalisation's pass:
  // the search below scores the same points with the same numbers (manifold()).
  GridTerms terms;
  const Normalisation n = normalisation(approach_angle, &terms);
  const Vector3& lo = arm_.joint_lower_limits;
  const Vector3& hi = arm_.joint_upper_limits;
  double best_q1 = 0.5 * (lo[0] + hi[0]);
  double best_q2 = 0.5 * (lo[1] + hi[1]);
  double best = -1.0;
  for (int i = 0; i < kGridSamples; ++i) {
    const double q1 = lo[0] + (hi[0] - lo[0]) * i / (kGridSamples - 1);
    for (int j = 0; j < kGridSamples; ++j) {
      const double q2 = lo[1] + (hi[1] - lo[1]) * j / (kGridSamples - 1);
      const GridTerm& term = terms[static_cast<std::size_t>(i) * kGridSamples + j];
      const double value = term.feasible ? (term.determinant * term.determinant / n.max_dexterity) *
                                               (term.reach / n.max_reach) * limitMeasure(q1, q2)
                                         : 0.0;
      // Mirror-image optima differ only by rounding: a tie goes to the larger q2 (see the header).
      const double tie = 1e-9 * std::max(best, 0.0);
      if (value > best + tie || (value >= best - tie && value > 0.0 && q2 > best_q2)) {
        best = value;
        best_q1 = q1;
        best_q2 = q2;
      }
    }
  }
  // Refinement: compass search from the best grid point, halving the step.
  double step = (hi[0] - lo[0]) / (kGridSamples - 1);
  while (step > 1e-10) {
    bool improved = false;
    for (const auto& [d1, d2] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
      const double value = manifold(best_q1 + d1 * step, best_q2 + d2 * step, approach_angle, n);
      if (value > best) {
        best = value;
        best_q1 += d1 * step;
        best_q2 += d2 * step;
        improved = true;
      }
    }
    if (!improved) step *= 0.5;
  }
  OptimalArmPose pose;
  pose.approach_angle = approach_angle;
  pose.joints = Vector3(best_q1, best_q2, approach_angle - best_q1 - best_q2);
  // The grid's normalisation again, unless q3's rounding moved the approach angle.
  const double pose_angle = approachAngle(pose.joints);
  pose.measures = pose_angle == approach_angle ? measures(pose.joints, n) : measures(pose.joints);
  const std::lock_guard<std::mutex> lock(cache_mutex_);
  cache_.emplace(key, pose);
  return pose;
}

ArmInverseKinematics ArmKinematics::inverse(const Vector2& target, double approach_angle,
                                            const Vector3& preferred) const {
  const Vector2 wrist = target - reach_ * unit(approach_angle);
  const double cosine = (wrist.squaredNorm() - a1_ * a1_ - a2_ * a2_) / (2.0 * a1_ * a2_);
  ArmInverseKinematics best;
  double best_distance = std::numeric_limits<double>::infinity();
  if (std::abs(cosine) <= 1.0) {
    for (const double branch : {1.0, -1.0}) {
      const double q2 = branch * std::acos(cosine);
      const double q1 =
          std::atan2(wrist.y(), wrist.x()) - std::atan2(a2_ * std::sin(q2), a1_ + a2_ * std::cos(q2));
      const Vector3 q(wrapAngle(q1), q2, wrapAngle(approach_angle - wrapAngle(q1) - q2));
      if (!withinLimits(q, 1e-9)) continue;
      const double distance = (q - preferred).norm();
      if (distance < best_distance) {
        best_distance = distance;
        best.joints = q;
        best.exact = true;
      }
    }
  }
  if (best.exact) {
    best.position_error_m = (endEffectorPosition(best.joints) - target).norm();
    best.approach_error_rad = wrapAngle(approachAngle(best.joints) - approach_angle);
    return best;
  }
  return closestReachable(target, approach_angle);
}

ArmInverseKinematics ArmKinematics::closestReachable(const Vector2& target, double approach_angle) const {
  const Vector3& lo = arm_.joint_lower_limits;
  const Vector3& hi = arm_.joint_upper_limits;
  // An approach angle no configuration can hold becomes the nearest one that can.
  const double delta = std::clamp(approach_angle, lo.sum(), hi.sum());
  // For a fixed q1 the distance to the target depends on link 2's direction only
  // through a circle, so the best q2 is the target direction clamped (angularly)
  // into the interval the limits and the approach constraint allow.
  const auto bestForQ1 = [&](double q1, double& q2_out) {
    const double q2_low = std::max(lo[1], delta - q1 - hi[2]);
    const double q2_high = std::min(hi[1], delta - q1 - lo[2]);
    if (q2_low > q2_high) return std::numeric_limits<double>::infinity();
    const Vector2 remaining = target - a1_ * unit(q1) - reach_ * unit(delta);
    const double wanted = std::atan2(remaining.y(), remaining.x()) - q1;
    double q2 = wrapAngle(wanted);
    if (q2 < q2_low || q2 > q2_high) {
      q2 = std::abs(wrapAngle(wanted - q2_low)) <= std::abs(wrapAngle(wanted - q2_high)) ? q2_low : q2_high;
    }
    q2_out = q2;
    return (endEffectorPosition(Vector3(q1, q2, delta - q1 - q2)) - target).norm();
  };
  double best_q1 = lo[0];
  double best_q2 = lo[1];
  double best_error = std::numeric_limits<double>::infinity();
  const double spacing = (hi[0] - lo[0]) / (kClosestSamples - 1);
  for (int i = 0; i < kClosestSamples; ++i) {
    const double q1 = lo[0] + spacing * i;
    double q2 = 0.0;
    const double error = bestForQ1(q1, q2);
    if (error < best_error) {
      best_error = error;
      best_q1 = q1;
      best_q2 = q2;
    }
  }
  // Golden-section refinement of q1 around the best sample.
  double left = std::max(lo[0], best_q1 - spacing);
  double right = std::min(hi[0], best_q1 + spacing);
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double a = right - ratio * (right - left);
    const double b = left + ratio * (right - left);
    double qa = 0.0;
    double qb = 0.0;
    if (bestForQ1(a, qa) < bestForQ1(b, qb)) {
      right = b;
    } else {
      left = a;
    }
  }
  double refined_q2 = 0.0;
  const double refined_q1 = 0.5 * (left + right);
  if (bestForQ1(refined_q1, refined_q2) < best_error) {
    best_q1 = refined_q1;
    best_q2 = refined_q2;
  }
  ArmInverseKinematics result;
  result.joints = Vector3(best_q1, best_q2, delta - best_q1 - best_q2);
  result.position_error_m = (endEffectorPosition(result.joints) - target).norm();
  result.approach_error_rad = wrapAngle(approachAngle(result.joints) - approach_angle);
  result.exact = result.position_error_m < 1e-9 && std::abs(result.approach_error_rad) < 1e-12;
  return result;
}

}  // namespace bondline
