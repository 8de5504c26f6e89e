// The tutorial's progress: where the learner is, which steps are done, and the progress file.
#include "vvrt/ui/model/tutorial.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/error.h"

namespace vvrt::ui {

namespace {
[[noreturn]] void fail(const std::string& where, const std::string& what) { throw SceneError(where + ": " + what); }
}  // namespace

Tutorial::Tutorial() : levels_(&tutorialLevels()) {}

const TutorialLevel& Tutorial::currentLevel() const { return (*levels_)[std::size_t(level_)]; }
const TutorialStep& Tutorial::currentStep() const { return currentLevel().steps[std::size_t(step_)]; }

std::size_t Tutorial::stepCount() const {
  std::size_t n = 0;
  for (const auto& l : *levels_) n += l.steps.size();
  return n;
}

std::size_t Tutorial::completedCount() const { return completed_.size(); }

void Tutorial::begin(const TutorialState& now) { start_ = std::make_unique<TutorialState>(now); }

bool Tutorial::update(const TutorialState& now) {
  if (!start_) {
    begin(now);
    return false;
  }
  if (currentCompleted()) return false;
  if (!currentStep().check(*start_, now)) return false;
  completed_.insert(currentStep().id);
  return true;
}

bool Tutorial::goTo(int level, int stepIndex, const TutorialState& now) {
  if (level < 0 || std::size_t(level) >= levels_->size()) return false;
  const auto& steps = (*levels_)[std::size_t(level)].steps;
  if (stepIndex < 0 || std::size_t(stepIndex) >= steps.size()) return false;
  level_ = level;
  step_ = stepIndex;
  begin(now);
  return true;
}

bool Tutorial::next(const TutorialState& now) {
  if (std::size_t(step_) + 1 < currentLevel().steps.size()) return goTo(level_, step_ + 1, now);
  return goTo(level_ + 1, 0, now);
}

bool Tutorial::previous(const TutorialState& now) {
  if (step_ > 0) return goTo(level_, step_ - 1, now);
  if (level_ == 0) return false;
  return goTo(level_ - 1, int((*levels_)[std::size_t(level_ - 1)].steps.size()) - 1, now);
}

std::string Tutorial::progressJson() const {
  nlohmann::json done = nlohmann::json::array();
  // In tutorial order, so the file reads like the tutorial.
  for (const auto& l : *levels_)
    for (const auto& s : l.steps)
      if (isCompleted(s.id)) done.push_back(s.id);
  return nlohmann::json{{"version", 1}, {"level", currentLevel().id}, {"step", currentStep().id}, {"completed", done}}
      .dump(1);
}

EditorResult Tutorial::loadProgressJson(const std::string& text, const std::string& where) {
  try {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      fail(where, std::string("not valid JSON (") + e.what() + ")");
    }
    if (!j.is_object())
      fail(where, "expected an object {\"version\": 1, \"level\": ..., \"step\": ..., \"completed\": [...]}");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k != "version" && k != "level" && k != "step" && k != "completed") fail(where, "unknown field '" + k + "'");
    }
    if (!j.contains("version") || !j["version"].is_number_integer())
      fail(where, "field 'version' must be the number 1");
    if (j["version"].get<int>() != 1) fail(where, "field 'version' is " + j["version"].dump() + ", this build reads 1");
    for (const char* k : {"level", "step"}) {
      if (!j.contains(k) || !j[k].is_string()) fail(where, std::string("field '") + k + "' must be a string (an id)");
    }
    const std::string levelId = j["level"].get<std::string>(), stepId = j["step"].get<std::string>();
    int li = -1, si = -1;
    for (std::size_t l = 0; l < levels_->size(); ++l) {
      if ((*levels_)[l].id != levelId) continue;
      li = int(l);
      const auto& steps = (*levels_)[l].steps;
      for (std::size_t s = 0; s < steps.size(); ++s)
        if (steps[s].id == stepId) si = int(s);
    }
    if (li < 0) fail(where, "field 'level': no level '" + levelId + "'");
    if (si < 0) fail(where, "field 'step': level '" + levelId + "' has no step '" + stepId + "'");
    std::set<std::string> done;
    if (j.contains("completed")) {
      const auto& c = j["completed"];
      if (!c.is_array()) fail(where, "field 'completed' must be an array of step ids");
      for (std::size_t i = 0; i < c.size(); ++i) {
        if (!c[i].is_string()) fail(where, "field 'completed[" + std::to_string(i) + "]' must be a string");
        const std::string id = c[i].get<std::string>();
        for (const auto& l : *levels_)
          for (const auto& s : l.steps)
            if (s.id == id) done.insert(id);  // steps that no longer exist are dropped
      }
    }
    level_ = li;
    step_ = si;
    completed_ = std::move(done);
    start_.reset();
    return {};
  } catch (const InputError& e) {
    return {false, e.what()};
  }
}

EditorResult Tutorial::saveProgress(const std::string& path) const {
  try {
    writeFileAtomic(path, progressJson() + "\n");
    return {};
  } catch (const InputError& e) {
    return {false, e.what()};
  }
}

EditorResult Tutorial::loadProgress(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {false, path + ": cannot open the tutorial progress file"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return loadProgressJson(ss.str(), path);
}

}  // namespace vvrt::ui
