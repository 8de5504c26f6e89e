// The tutorial panel's state: the tutorial (levels, steps, progress) and the scenarios tab (the
// chosen scenario, its run and verdict, and the worker that starts and checks it).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <thread>

#include "vvrt/ui/background_task.h"
#include "vvrt/ui/model/tutorial.h"

namespace vvrt::ui {

struct ScenarioWork {
  std::shared_ptr<const ScenarioRun> started;  // Start: the new run (its references rendered)
  std::optional<ScenarioResult> result;        // Check: the verdict
  std::thread::id thread;
};

struct TutorialPanelState {
  Tutorial tutorial;
  int scenarioIndex = 0;
  std::shared_ptr<const ScenarioRun> scenario;  // shared with a check running on the worker
  std::optional<ScenarioResult> scenarioResult;
  BackgroundTask<ScenarioWork> scenarioTask;
  std::uint64_t scenarioGeneration = 0, taskGeneration = 0;  // a switch drops a stale outcome
  bool taskIsCheck = false;
  std::thread::id workerThread;  // where the last finished scenario work ran
  bool showHint = false;
  bool showDetails = false;  // the step's details under its first sentence
};

}  // namespace vvrt::ui
