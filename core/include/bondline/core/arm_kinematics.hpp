#pragma once
// Kinematics of the 3-DoF planar arm (paper section 3.1). The arm moves in its
// base frame L0, whose x axis is body forward and whose y axis is body up; a
// joint angle is positive from L0 x towards L0 y. With a = link lengths and d =
// joint 3 to the payload's contact face:
//   p_0^ee = [a1 C1 + a2 C12 + d C123,  a1 S1 + a2 S12 + d S123]        (eq. 1)
// and the approach angle (the tool axis in L0, the paper's z_0^ee) is q1+q2+q3.
// The paper writes both links as a1; we keep the real lengths.
#include <Eigen/Core>
#include <map>
#include <mutex>
#include <vector>

#include "bondline/core/frames.hpp"
#include "bondline/core/vehicle_parameters.hpp"

namespace bondline {

using Vector2 = Eigen::Vector2d;
using Matrix2 = Eigen::Matrix2d;

struct ArmInverseKinematics {
  Vector3 joints = Vector3::Zero();
  bool exact = false;              // the target is reached within 1e-9 m at the requested angle
  double position_error_m = 0.0;   // distance of the reached point from the target
  double approach_error_rad = 0.0; // reached approach angle minus the requested one
};

struct ManipulabilityMeasures {
  double dexterity = 0.0;   // |J^T J| of the reduced Jacobian, normalised to [0, 1]
  double reach = 0.0;       // p^T p, normalised to [0, 1]
  double limits = 0.0;      // eq. (6), in [0, 1]: 1 in the middle of the joint ranges
  double manifold = 0.0;    // dexterity * reach * limits
};

struct OptimalArmPose {
  double approach_angle = 0.0;
  Vector3 joints = Vector3::Zero();
  ManipulabilityMeasures measures;
};

class ArmKinematics {
 public:
  explicit ArmKinematics(const ArmParameters& arm);

  // Eq. (1): the contact-face centre in L0.
  Vector2 endEffectorPosition(const Vector3& joints) const;
  static double approachAngle(const Vector3& joints) { return joints.sum(); }
  // The wrist (joint 3) position in L0.
  Vector2 wristPosition(const Vector3& joints) const;

  // Fixed transform body -> L0 (T_B^0): on top of the body, L0 y along body z.
  Pose baseInBody() const;
  // Eq. (2): world -> body -> L0 -> end-effector. The end-effector frame is the
  // tool frame: x along the approach axis (the paper's z_ee), z in the arm plane.
  Pose endEffectorInBody(const Vector3& joints) const;
  // Its orientation alone (the F/T chain needs only that, at 500 Hz).
  static Quaternion endEffectorOrientationInBody(const Vector3& joints) {
    return Quaternion(Eigen::AngleAxisd(approachAngle(joints), -Vector3::UnitY()));
  }
  Pose endEffectorInWorld(const Pose& body_in_world, const Vector3& joints) const;

  // Reduced Jacobian under the approach constraint q3 = delta - q1 - q2 (eq. 5):
  // columns d p / d q1 and d p / d q2 with delta held.
  Matrix2 reducedJacobian(double q1, double q2) const;

  // Closed-form inverse kinematics for a contact-face position in L0 and an
  // approach angle. Exact solutions within the joint limits are preferred, the
  // elbow branch closest to `preferred` first. Otherwise "closest" means: the
  // configuration within all joint limits that keeps the approach angle exactly
  // at delta and minimises the Euclidean distance of the contact face to the
  // target; if no configuration within limits can hold delta at all, the one
  // whose approach angle is nearest to delta, then nearest in position.
  ArmInverseKinematics inverse(const Vector2& target, double approach_angle, const Vector3& preferred) const;

  // Eq. (6) generalised to asymmetric limits: prod over joints 1, 2 of
  // (q - lo)(hi - q) / ((hi - lo)/2)^2; equals the paper's form for lo = -hi.
  double limitMeasure(double q1, double q2) const;
  // The measures of a configuration whose approach angle is delta = q1+q2+q3,
  // normalised by their maxima over the feasible (q1, q2) for that delta.
  ManipulabilityMeasures measures(const Vector3& joints) const;
  // q*: global grid search over feasible (q1, q2), then local refinement. Cached per delta.
  // Tie-break: grid points whose manifold values agree to a relative 1e-9 are a
  // tie, and the one with the larger q2 (the elbow bent towards L0 +y) wins.
  // With symmetric joint limits at delta = 0 the measure is even under
  // (q1, q2, q3) -> (-q1, -q2, -q3), so there are two mirror-image optima of
  // equal value; the rule picks the one with q2 > 0 (contact face above the
  // base axis) by intent, not by whichever rounding the grid scan meets first.
  OptimalArmPose optimalPose(double approach_angle) const;

  const ArmParameters& parameters() const { return arm_; }
  double reach() const { return reach_; }

 private:
  struct Normalisation {
    double max_dexterity = 1.0;
    double max_reach = 1.0;
  };
  bool withinLimits(const Vector3& joints, double tolerance = 1e-12) const;
  bool feasible(double q1, double q2, double approach_angle) const;
  // One grid point's terms of the manifold measure (see manifold()).
  struct GridTerm {
    bool feasible = false;
    double determinant = 0.0;
    double reach = 0.0;  // squared
  };
  using GridTerms = std::vector<GridTerm>;
  // `terms`, when given, receives every grid point's terms (row q1, column q2).
  Normalisation normalisation(double approach_angle, GridTerms* terms = nullptr) const;
  ManipulabilityMeasures measures(const Vector3& joints, const Normalisation& normalisation) const;
  double manifold(double q1, double q2, double approach_angle, const Normalisation& normalisation) const;
  ArmInverseKinematics closestReachable(const Vector2& target, double approach_angle) const;

  ArmParameters arm_;
  double a1_;
  double a2_;
  double reach_;  // joint 3 to the contact face
  mutable std::mutex cache_mutex_;
  mutable std::map<long long, OptimalArmPose> cache_;
};

}  // namespace bondline
