// The tutorial panel on ui/model's Tutorial (levels and steps: text, the action, completion
// from the TutorialState checked each frame in TeachingUi::endPanels) and the scenarios (goal,
// hint, start and check).
#include <algorithm>

#include <imgui.h>

#include "session/live_scene.h"
#include "ui/panels/panel_util.h"
#include "ui/teaching_ui.h"

namespace vvrt::ui {

void TeachingUi::tutorialPanel(UiFrame& frame) {
  if (ImGui::BeginTabBar("tutorial tabs")) {
    if (ImGui::BeginTabItem("Tutorial")) {
      const TutorialLevel& level = tutorial_.currentLevel();
      const TutorialStep& step = tutorial_.currentStep();
      const int levels = int(tutorial_.levels().size());
      ImGui::SetNextItemWidth(220);
      if (ImGui::BeginCombo("##level", ("Level " + std::to_string(tutorial_.levelIndex() + 1) + ": " + level.title).c_str())) {
        for (int i = 0; i < levels; ++i) {
          const std::string label = "Level " + std::to_string(i + 1) + ": " + tutorial_.levels()[std::size_t(i)].title;
          if (ImGui::Selectable(label.c_str(), i == tutorial_.levelIndex())) tutorial_.goTo(i, 0, tutorialState(frame));
        }
        ImGui::EndCombo();
      }
      ImGui::SameLine();
      ImGui::Text("step %d/%zu", tutorial_.stepIndex() + 1, level.steps.size());
      const float done = float(tutorial_.completedCount()) / float(std::max<std::size_t>(1, tutorial_.stepCount()));
      ImGui::ProgressBar(done, ImVec2(-1, 0),
                         (std::to_string(tutorial_.completedCount()) + "/" + std::to_string(tutorial_.stepCount()) + " done").c_str());
      ImGui::PushStyleColor(ImGuiCol_Text, kAccentColour);
      ImGui::TextWrapped("%s", step.title.c_str());
      ImGui::PopStyleColor();
      ImGui::TextWrapped("%s", step.text.c_str());
      note("Tutorial/text");
      const bool completed = tutorial_.currentCompleted();
      ImGui::PushStyleColor(ImGuiCol_Text, completed ? kOkColour : ImVec4(0.75f, 0.85f, 1.0f, 1.0f));
      ImGui::TextWrapped("%s %s", completed ? (options_.unicode ? "✓ Done:" : "Done:") : "Your turn:", step.action.c_str());
      ImGui::PopStyleColor();
      note("Tutorial/action");
      ImGui::BeginDisabled(tutorial_.levelIndex() == 0 && tutorial_.stepIndex() == 0);
      if (ImGui::Button("< Back")) tutorial_.previous(tutorialState(frame));
      note("Tutorial/Back");
      ImGui::EndDisabled();
      ImGui::SameLine();
      if (ImGui::Button(completed ? "Next >" : "Skip >")) tutorial_.next(tutorialState(frame));
      note("Tutorial/Next");
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Scenarios")) {
      const std::vector<ScenarioInfo>& list = scenarios();
      scenarioIndex_ = std::clamp(scenarioIndex_, 0, std::max(0, int(list.size()) - 1));
      if (list.empty()) {
        ImGui::TextUnformatted("No scenarios.");
      } else {
        ImGui::SetNextItemWidth(-1);
        if (ImGui::BeginCombo("##scenario", list[std::size_t(scenarioIndex_)].title.c_str())) {
          for (int i = 0; i < int(list.size()); ++i) {
            if (ImGui::Selectable(list[std::size_t(i)].title.c_str(), i == scenarioIndex_)) {
              scenarioIndex_ = i;
              scenario_.reset();
              scenarioResult_.reset();
              showHint_ = false;
            }
          }
          ImGui::EndCombo();
        }
        const ScenarioInfo& info = list[std::size_t(scenarioIndex_)];
        ImGui::TextWrapped("Goal: %s", info.goal.c_str());
        if (ImGui::SmallButton(showHint_ ? "Hide hint" : "Hint")) showHint_ = !showHint_;
        if (showHint_) ImGui::TextWrapped("%s", info.hint.c_str());
        if (ImGui::Button(scenario_ ? "Start again" : "Start")) {
          try {
            scenario_ = std::make_unique<ScenarioRun>(info.id, tutorialState(frame), frame.live.session.volume());
            scenarioResult_.reset();
          } catch (const std::exception& e) {
            setMessage(e.what(), true);
          }
        }
        note("Scenario/Start");
        ImGui::SameLine();
        ImGui::BeginDisabled(!scenario_);
        if (ImGui::Button("Check")) scenarioResult_ = scenario_->check(tutorialState(frame), frame.live.session.volume());
        note("Scenario/Check");
        ImGui::EndDisabled();
        if (scenarioResult_) messageLine((scenarioResult_->passed ? "Passed: " : "Not yet: ") + scenarioResult_->message, !scenarioResult_->passed);
      }
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
}

}  // namespace vvrt::ui
