#pragma once
// How a scenario ended, as a value: the outcome, which the summary and the exit code act on, and the words the
// recording and the summary line print (ruckig's result enums, with the words beside).
#include <cstdint>

#include "common/trial/trial_row.hpp"

namespace forcelink::master {

enum class ScenarioOutcome : std::uint8_t {
  kTaskFinished,    ///< "task finished": the one ending that is a completion
  kLostControl,     ///< "lost control": the scripted operator's hand ran away from the task
  kTargetsGivenUp,  ///< "reach task over, some targets given up"
  kTaskTimeLimit,   ///< "time limit of the reach task": the script's own limit, before the trial's
};

constexpr const char* to_string(ScenarioOutcome o) noexcept {
  switch (o) {
    case ScenarioOutcome::kTaskFinished:
      return kTaskFinished;
    case ScenarioOutcome::kLostControl:
      return "lost control";
    case ScenarioOutcome::kTargetsGivenUp:
      return "reach task over, some targets given up";
    case ScenarioOutcome::kTaskTimeLimit:
      return "time limit of the reach task";
  }
  return kTaskFinished;
}

struct ScenarioEnd {
  ScenarioOutcome outcome = ScenarioOutcome::kTaskFinished;
  const char* text = to_string(outcome);  ///< a literal, or words that outlive the trial

  constexpr ScenarioEnd() = default;
  constexpr ScenarioEnd(ScenarioOutcome o) noexcept : outcome(o), text(to_string(o)) {}  // NOLINT: implicit
  constexpr ScenarioEnd(ScenarioOutcome o, const char* words) noexcept : outcome(o), text(words) {}
};

}  // namespace forcelink::master
