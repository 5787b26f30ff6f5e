#include "support/desk_rig.hpp"

#include <stdexcept>

#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/orchestrator/journal_resume.hpp"

namespace bondline::testing {

DeskRig::DeskRig(const std::string& journal_path, bool resume, ScriptedVehicleLink* running, double start_s,
                 orchestrator::MissionDeskOptions desk_options)
    : own_agents(kDeskRigTarget + Vector3(0.0, 0.02, -0.01), -Vector3::UnitX()),
      agents(running ? *running : own_agents),
      now(start_s) {
  auto opened = orchestrator::Journal::open(journal_path);
  if (!opened) throw std::runtime_error(opened.message());
  journal = std::move(opened.value());
  link = std::make_unique<orchestrator::JournalingVehicleLink>(agents, *journal);
  orchestrator = std::make_unique<orchestrator::Orchestrator>(*link, behaviors::MissionPolicy{}, journal->lastGoalId() + 1);
  if (resume) {
    // Hear from the fleet first, then keep what the agents still run.
    agents.setTime(now);
    if (const auto updated = orchestrator->update(now); !updated) throw std::runtime_error(updated.message());
    auto resumed = orchestrator::resumeFromJournal(*orchestrator, *journal, {}, now);
    if (!resumed) throw std::runtime_error(resumed.message());
    if (!resumed.value().warnings.empty()) throw std::runtime_error(resumed.value().warnings.front());
    interrupted = resumed.value().interrupted;
    reattached = resumed.value().reattached;
  }
  auto made = orchestrator::MissionDesk::create(*orchestrator, *journal, desk_options);
  if (!made) throw std::runtime_error(made.message());
  desk = std::move(made.value());
}

void DeskRig::step() {
  now += 0.1;
  agents.setTime(now);
  link->setTime(now);
  if (const auto stepped = desk->step(now); !stepped) throw std::runtime_error(stepped.message());
}

bool DeskRig::runUntil(const std::function<bool()>& done, double max_s) {
  const double end = now + max_s;
  while (now < end) {
    step();
    if (done()) return true;
  }
  return false;
}

}  // namespace bondline::testing
