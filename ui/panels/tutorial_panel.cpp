// The tutorial panel on ui/model's Tutorial (levels and steps: text, the action, completion
// from the TutorialState checked each frame in TeachingUi::endPanels) and the scenarios (goal,
// hint, start and check).
#include <algorithm>
#include <functional>
#include <memory>
#include <thread>

#include <imgui.h>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/ui/panels/panel_util.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

void TeachingUi::tutorialPanel(UiFrame& frame) {
  if (ImGui::BeginTabBar("tutorial tabs")) {
    const bool tutorialTab = ImGui::BeginTabItem("Tutorial");
    note("Tutorial/tab Tutorial");
    tip("Levels that follow the steps of raycasting, each step with something to do.");
    if (tutorialTab) {
      const TutorialLevel& level = tutorialPanel_.tutorial.currentLevel();
      const TutorialStep& step = tutorialPanel_.tutorial.currentStep();
      const int levels = int(tutorialPanel_.tutorial.levels().size());
      // The level's whole title: the combo gets the panel's width (a fixed width cut it off).
      const std::string current =
          "Level " + std::to_string(tutorialPanel_.tutorial.levelIndex() + 1) + ": " + level.title;
      ImGui::SetNextItemWidth(-1);
      if (ImGui::BeginCombo("##level", current.c_str())) {
        for (int i = 0; i < levels; ++i) {
          const std::string label =
              "Level " + std::to_string(i + 1) + ": " + tutorialPanel_.tutorial.levels()[std::size_t(i)].title;
          if (ImGui::Selectable(label.c_str(), i == tutorialPanel_.tutorial.levelIndex()))
            tutorialPanel_.tutorial.goTo(i, 0, tutorialState(frame));
        }
        ImGui::EndCombo();
      }
      note("Tutorial/Level");
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s\nChoose a level; each follows one step of raycasting.", current.c_str());
      // One row to find the way: the step, Back and Next, the progress over all levels.
      const bool completed = tutorialPanel_.tutorial.currentCompleted();
      ImGui::AlignTextToFramePadding();
      ImGui::Text("Step %d of %zu", tutorialPanel_.tutorial.stepIndex() + 1, level.steps.size());
      ImGui::SameLine();
      ImGui::BeginDisabled(tutorialPanel_.tutorial.levelIndex() == 0 && tutorialPanel_.tutorial.stepIndex() == 0);
      if (ImGui::Button("< Back")) tutorialPanel_.tutorial.previous(tutorialState(frame));
      note("Tutorial/Back");
      tip("The previous step.");
      ImGui::EndDisabled();
      ImGui::SameLine();
      if (ImGui::Button(completed ? "Next >" : "Skip >")) tutorialPanel_.tutorial.next(tutorialState(frame));
      note("Tutorial/Next");
      tip(completed ? "On to the next step." : "Go on without doing this step (it stays not done).");
      ImGui::SameLine();
      const float done = float(tutorialPanel_.tutorial.completedCount()) /
                         float(std::max<std::size_t>(1, tutorialPanel_.tutorial.stepCount()));
      ImGui::ProgressBar(done, ImVec2(-1, 0),
                         (std::to_string(tutorialPanel_.tutorial.completedCount()) + "/" +
                          std::to_string(tutorialPanel_.tutorial.stepCount()) + " done")
                             .c_str());
      note("Tutorial/progress");
      tip("Steps completed, in all levels.");
      ImGui::PushStyleColor(ImGuiCol_Text, kAccentColour);
      ImGui::TextWrapped("%s", step.title.c_str());
      ImGui::PopStyleColor();
      const std::string action =
          std::string(completed ? (options_.unicode ? "✓ Done: " : "Done: ") : "Your turn: ") + step.action;
      // The step at a glance: its one plain sentence and what to do; the details a click away
      // (they scroll in their own region when the panel is short, the action stays in sight).
      wrappedText(step.lead.empty() ? step.text : step.lead);
      note("Tutorial/lead");
      ImGui::PushStyleColor(ImGuiCol_Text, completed ? kOkColour : ImVec4(0.75f, 0.85f, 1.0f, 1.0f));
      wrappedText(action);
      ImGui::PopStyleColor();
      note("Tutorial/action");
      if (!step.lead.empty()) {
        if (ImGui::SmallButton(tutorialPanel_.showDetails ? "Fewer details" : "More details..."))
          tutorialPanel_.showDetails = !tutorialPanel_.showDetails;
        note("Tutorial/details button");
        if (tutorialPanel_.showDetails) {
          ImGui::BeginChild("step text", ImVec2(0, 0), false);
          ImGui::TextWrapped("%s", step.text.c_str());
          note("Tutorial/text");
          ImGui::EndChild();
        }
      }
      ImGui::EndTabItem();
    }
    const bool scenarioTab = ImGui::BeginTabItem("Scenarios");
    note("Tutorial/tab Scenarios");
    tip("Challenges with a goal and a check: put what you learnt to use.");
    if (scenarioTab) {
      const std::vector<ScenarioInfo>& list = scenarios();
      tutorialPanel_.scenarioIndex = std::clamp(tutorialPanel_.scenarioIndex, 0, std::max(0, int(list.size()) - 1));
      if (list.empty()) {
        ImGui::TextUnformatted("No scenarios.");
      } else {
        const bool working = tutorialPanel_.scenarioTask.active();
        ImGui::SetNextItemWidth(-1);
        if (ImGui::BeginCombo("##scenario", list[std::size_t(tutorialPanel_.scenarioIndex)].title.c_str())) {
          for (int i = 0; i < int(list.size()); ++i) {
            if (ImGui::Selectable(list[std::size_t(i)].title.c_str(), i == tutorialPanel_.scenarioIndex) &&
                i != tutorialPanel_.scenarioIndex) {
              tutorialPanel_.scenarioIndex = i;
              tutorialPanel_.scenario.reset();
              tutorialPanel_.scenarioResult.reset();
              ++tutorialPanel_.scenarioGeneration;  // a check still running belongs to the old one
              tutorialPanel_.showHint = false;
            }
            note("Scenario/item " + list[std::size_t(i)].id);
          }
          ImGui::EndCombo();
        }
        note("Scenario/choose");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Choose a challenge: a goal to reach with the settings.");
        const ScenarioInfo& info = list[std::size_t(tutorialPanel_.scenarioIndex)];
        ImGui::TextWrapped("Goal: %s", info.goal.c_str());
        if (ImGui::SmallButton(tutorialPanel_.showHint ? "Hide hint" : "Hint"))
          tutorialPanel_.showHint = !tutorialPanel_.showHint;
        note("Scenario/Hint");
        if (tutorialPanel_.showHint) ImGui::TextWrapped("%s", info.hint.c_str());
        // Start and Check run the CPU tracer (reference images, the check's images) on the worker.
        auto runOnWorker = [&](bool isCheck, std::function<ScenarioWork()> work) {
          tutorialPanel_.taskIsCheck = isCheck;
          tutorialPanel_.taskGeneration = tutorialPanel_.scenarioGeneration;
          tutorialPanel_.scenarioTask.start(
              [work = std::move(work)](const std::function<void(float)>&, const std::atomic<bool>&) {
                ScenarioWork w = work();
                w.thread = std::this_thread::get_id();
                return w;
              });
        };
        ImGui::BeginDisabled(working);
        if (ImGui::Button(tutorialPanel_.scenario ? "Start again" : "Start")) {
          ++tutorialPanel_.scenarioGeneration;
          const TutorialState state = tutorialState(frame);
          const std::shared_ptr<const Volume> volume = frame.live.session.volumePtr();
          const std::string id = info.id;
          tutorialPanel_.scenarioResult.reset();
          runOnWorker(false, [id, state, volume] {
            ScenarioWork w;
            w.started = std::make_shared<const ScenarioRun>(id, state, *volume, ScenarioOptions{});
            return w;
          });
        }
        note("Scenario/Start");
        if (ImGui::IsItemHovered()) {
          ImGui::SetTooltip(
              "Remember the settings now as the start (and render its reference picture); then change "
              "the settings and press Check.");
        }
        ImGui::SameLine();
        ImGui::BeginDisabled(!tutorialPanel_.scenario);
        if (ImGui::Button("Check") && tutorialPanel_.scenario) {
          const std::shared_ptr<const ScenarioRun> run = tutorialPanel_.scenario;
          const TutorialState state = tutorialState(frame);
          const std::shared_ptr<const Volume> volume = frame.live.session.volumePtr();
          runOnWorker(true, [run, state, volume] {
            ScenarioWork w;
            w.result = run->check(state, *volume);
            return w;
          });
        }
        note("Scenario/Check");
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
          ImGui::SetTooltip(tutorialPanel_.scenario ? "Judge the settings now against the goal."
                                                    : "Press Start first.");
        }
        ImGui::EndDisabled();
        ImGui::EndDisabled();
        if (tutorialPanel_.scenarioTask.active()) {
          // The tracer runs on the worker; the panels stay live.
          ImGui::SameLine();
          const char* spin[] = {"|", "/", "-", "\\"};
          ImGui::TextDisabled("%s %s",
                              tutorialPanel_.taskIsCheck ? "checking..." : "starting (rendering the reference)...",
                              spin[int(ImGui::GetTime() * 8.0) % 4]);
          note("Scenario/working");
        } else if (tutorialPanel_.scenario && !tutorialPanel_.scenarioResult) {
          ImGui::SameLine();
          ImGui::TextDisabled("started: change the settings, then Check");
        }
        if (tutorialPanel_.scenarioResult) {
          // The last verdict stays until the next Check (greyed while a new one runs).
          const bool again = tutorialPanel_.scenarioTask.active();
          if (again) ImGui::BeginDisabled();
          messageLine((tutorialPanel_.scenarioResult->passed ? "Passed: " : "Not yet: ") +
                          tutorialPanel_.scenarioResult->message,
                      !tutorialPanel_.scenarioResult->passed);
          note("Scenario/result");
          if (again) ImGui::EndDisabled();
        }
      }
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
}

}  // namespace vvrt::ui
