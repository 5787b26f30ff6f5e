#pragma once
// The skills that touch the surface: contact (approach along the normal until
// the tool meets it, then raise the force), hold (keep the force for the cure
// time, on the agent's clock) and detach (lower the force, release the sensor,
// back off). They share one ContactSession, which the executor owns, so the
// force filters, the adaptation, the contact point and the surface's
// stiffness measurement carry over from one skill to the next.
#include <optional>

#include "bondline/agents/contact/blob_overlap.hpp"
#include "bondline/agents/contact/force_controlled_motion.hpp"
#include "bondline/agents/contact/surface_stiffness_estimator.hpp"
#include "bondline/agents/skills/skill.hpp"
#include "bondline/agents/skills/skill_parameters.hpp"
#include "bondline/core/units.hpp"

namespace bondline::skills {

// What the surface stiffness estimator is fed (SurfaceStiffnessEstimator):
// the free approach, the force ramp and first moments on the surface (the
// touch's onset run may outlast the approach), and the steady hold.
enum class StiffnessWindow { none, approach, pressing, steady_hold };

struct ContactSession {
  ContactSession(std::shared_ptr<const ArmKinematics> kinematics, const ContactParameters& contact,
                 double vehicle_mass, double gravity = kStandardGravity)
      : motion(std::move(kinematics), contact, vehicle_mass, gravity) {}

  // The wrist sensor's sample: into the force chain and, in a window, the estimator.
  void absorbForce(const ForceTorqueSample& sample, const control::VehicleEstimate& estimate);
  // A new odometry sample is a new depth sample for the estimator.
  void absorbPose(const control::VehicleEstimate& estimate);

  contact::ForceControlledMotion motion;
  contact::SurfaceStiffnessEstimator stiffness;
  StiffnessWindow window = StiffnessWindow::none;  // set by the skill of each tick
  bool sought = false;                // a contact skill has set the surface's geometry (there is one to back off from)
  bool established = false;           // the tool is on the surface
  Vector3 contact_point = Vector3::Zero();  // x_e while pressing
  double force_n = 0.0;               // the force reference's magnitude now
  std::optional<double> contact_time_s;

 private:
  std::optional<double> last_pose_time_s_;
};

// What a hold and a detach judge the bond by (SkillGoal::window_min_n ...
// required_overlap): the resin's force window and the blob the mission locked.
struct BondCheck {
  double window_min_n = 0.0;
  double window_max_n = 0.0;  // 0: no window
  std::optional<contact::LockedBlob> blob;
  double required_overlap = 0.0;

  static BondCheck fromGoal(const SkillGoal& goal);
  bool hasWindow() const { return window_max_n > 0.0; }
  // The glued face's fraction over the blob at this estimate; -1 without a blob.
  double faceOverlap(const ContactSession& session, const control::VehicleEstimate& estimate) const;
};

class ContactSkill final : public Skill {
 public:
  ContactSkill(ContactSession& session, const Vector3& target, const Vector3& normal, double force_n,
               const ContactSkillParameters& parameters);
  SkillTick update(const SkillInputs& inputs) override;
  bool usesForceSensor() const override { return true; }

 private:
  enum class Stage { settle, approach, press };
  ContactSession& session_;
  Vector3 target_;
  Vector3 normal_;
  double force_n_;
  ContactSkillParameters parameters_;
  Stage stage_ = Stage::settle;
  std::optional<double> stage_start_s_;
  Vector3 standoff_ = Vector3::Zero();
  double within_since_s_ = -1.0;
  double limited_since_s_ = -1.0;  // held at the press depth limit short of the force since
};

class HoldSkill final : public Skill {
 public:
  // `check`: the hold accounts, at every tick, the time the filtered force
  // along the normal is outside the window or the face is off the blob
  // (reported as Skill::outsideWindowSeconds); the mission decides the bond.
  HoldSkill(ContactSession& session, double force_n, double duration_s, const ContactSkillParameters& parameters,
            BondCheck check = {});
  SkillTick update(const SkillInputs& inputs) override;
  bool usesForceSensor() const override { return true; }

 private:
  ContactSession& session_;
  double force_n_;
  double duration_s_;
  ContactSkillParameters parameters_;
  std::optional<double> start_s_;
  double last_s_ = 0.0;
  double below_since_s_ = -1.0;
  double limited_since_s_ = -1.0;
  BondCheck check_;
  double outside_window_s_ = 0.0;
};

class DetachSkill final : public Skill {
 public:
  // `release`: let go of the sensor at once (a cure completed), then lower the
  // force and back off; false backs off with it. With a blob in `check`, a
  // release is decided at the first tick: a glued face less than
  // required_overlap over the blob (the agent's estimate) is not let go of,
  // the sensor is kept and the skill fails (SkillFailure::off_resin) once
  // backed off.
  DetachSkill(ContactSession& session, bool release, const ContactSkillParameters& parameters, BondCheck check = {});
  SkillTick update(const SkillInputs& inputs) override;
  bool usesForceSensor() const override { return true; }

 private:
  ContactSession& session_;
  bool release_;
  ContactSkillParameters parameters_;
  std::optional<double> start_s_;
  double start_force_n_ = 0.0;
  Vector3 start_point_ = Vector3::Zero();
  BondCheck check_;
  std::optional<std::string> kept_because_;  // the release refused: why
};

// The force-controlled command for this tick: x_e at `planned`, the force
// reference along the session's inward normal.
SkillTick forceControlledTick(ContactSession& session, const SkillInputs& inputs, const Vector3& planned,
                              double force_n, double beta, bool pressing, bool trim, bool tracking);

}  // namespace bondline::skills
