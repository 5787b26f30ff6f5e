#pragma once
// A restarted service brought back to what its journal shows, in one call:
// hear the fleet's latest states (the caller has updated the orchestrator
// first), re-attach the started missions whose agents still run the goals the
// journal last sent (restored from their snapshots with Orchestrator::adopt),
// mark the other started ones `interrupted`, and queue again the missions that
// never left the queue, in their submission order. `bondline serve` and the
// tests that restart a service use this one sequence.
#include <string>
#include <vector>

#include "bondline/core/result.hpp"
#include "bondline/orchestrator/journal.hpp"
#include "bondline/orchestrator/orchestrator.hpp"

namespace bondline::orchestrator {

struct JournalResumeOptions {
  // False when the world is new (an embedded simulation starts afresh): no
  // agent can still be running a journaled goal, so every started mission is
  // interrupted without asking the fleet.
  bool agents_may_still_run = true;
  std::string interrupted_reason = "the service restarted and no agent confirmed the mission's goals";
};

struct JournalResumeSummary {
  std::vector<std::string> reattached;
  std::vector<std::string> interrupted;
  std::vector<std::string> requeued;
  // A mission the journal confirmed but the orchestrator refused to adopt or
  // queue again: named with the reason; the rest still resumed.
  std::vector<std::string> warnings;
};

// Fails (and changes nothing) only when the journal cannot record the
// interruptions.
Result<JournalResumeSummary, JournalCode> resumeFromJournal(Orchestrator& orchestrator, Journal& journal,
                                                            const JournalResumeOptions& options, double now_s);

}  // namespace bondline::orchestrator
