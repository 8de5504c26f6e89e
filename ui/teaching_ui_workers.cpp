// TeachingUi::pollWorkers: what the panels' workers (volume and scene loads, Render Image, the
// scenarios' Start and Check, the error measurement) produced, applied on the UI thread at the
// start of a frame.
#include <utility>

#include "vvrt/engine/input/orbit_controller.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/error.h"
#include "vvrt/ui/model/teaching_defaults.h"
#include "vvrt/ui/scene_framing.h"
#include "vvrt/ui/teaching_ui.h"

namespace vvrt::ui {

void TeachingUi::pollWorkers(UiFrame& frame) {
  engine::LiveScene& live = frame.live;
  if (auto outcome = dataset_.task.take()) {
    const bool keepTransferFunction = std::exchange(dataset_.keepTransferFunction, false);
    if (outcome->cancelled) {
      setMessage("Loading " + dataset_.pendingSource.source + " was cancelled; the previous volume stays.", false);
      dataset_.pendingScene.reset();
    } else if (!outcome->value) {
      setMessage(outcome->error + " (the previous volume stays)", true);
      dataset_.pendingScene.reset();
    } else {
      const std::string name = dataset_.pendingSource.source;
      live.session.setVolume(outcome->value->volume, dataset_.pendingSource);
      if (dataset_.pendingScene) {
        // A scene file: all of its state, now that its volume is here.
        const Scene& s = *dataset_.pendingScene;
        live.session.setTransferFunction(s.transferFunction);
        applySettings(frame, s.render);
        try {
          live.session.setModel(s.model);
          live.session.setVirtualScreen(s.virtualScreen);
          live.session.setImageSize(s.imageSize);
          live.session.setObserverCamera(s.camera);
        } catch (const InputError& e) {
          setMessage(e.what(), true);
        }
        if (frame.orbit) frame.orbit->setCamera(s.camera);
        // Its meshes, read with the volume, replace the last scene's (the scene tab lists them).
        sceneFile_.meshes.emplace();
        for (std::size_t i = 0; i < s.meshes.size() && i < outcome->value->meshFiles.size(); ++i)
          sceneFile_.meshes->push_back({s.meshes[i], outcome->value->meshFiles[i]});
        live.setMeshes(placedMeshes(*sceneFile_.meshes));
        live.session.setMeshPlacements(s.meshes);
        tfPanel_.preset.clear();  // the scene's own TF: the box shows its dataset's preset again
        setMessage("Loaded the scene (" + name + ")", false);
        dataset_.pendingScene.reset();
      } else if (keepTransferFunction) {
        // Another volume of the same 4-D file: the same data, so the learner's TF, step and view stay.
        setMessage("Loaded volume " + std::to_string(live.session.volume().frame) + " of " +
                       std::to_string(live.session.volume().frameCount) + " (" + name + ")",
                   false);
      } else {
        // A dataset brings its own transfer function (VVRT: a preset per dataset).
        tfPanel_.editor.applyPresetForDataset(name);
        tfPanel_.preset = TransferFunctionEditor::presetForDataset(name);  // the Preset box follows
        live.session.setTransferFunction(tfPanel_.editor.transferFunction());
        tfPanel_.pushedRevision = tfPanel_.editor.revision();
        tfPanel_.seenSessionRevision = live.session.tfRevision();
        // And a sample distance to teach with: a handful of samples per ray (teaching_defaults.h).
        RenderSettings r = live.session.scene().render;
        r.stepVoxels = teachingStepVoxels(outcome->value->volume->dims());
        applySettings(frame, r);
        // The new box in view, whatever its size, upright under the new data's up.
        if (frame.orbit) frame.orbit->setWorldUp(live.session.up());
        const Camera framed = frameTeachingScene(live.session.scene(), live.session.volume());
        if (frame.orbit) frame.orbit->flyTo(framed, 0.8f);
        if (frame.homeCamera) *frame.homeCamera = framed;  // Home comes back to the new framing
        setMessage("Loaded " + name, false);
      }
      selectPixel(frame, std::nullopt);
      --ray_.pixelSelections;  // not the learner's click
      ray_.calculation.reset();
    }
  }
  if (auto outcome = renderImage_.task.take()) {
    if (outcome->value) {
      renderImage_.image = std::move(outcome->value->image);
      renderImage_.stats = outcome->value->stats;
      renderImage_.textureDirty = true;
      ++renderImage_.imagesRendered;
      setMessage(
          "Rendered " + std::to_string(renderImage_.image.width) + "x" + std::to_string(renderImage_.image.height),
          false);
    } else if (outcome->cancelled) {
      setMessage("Render cancelled", false);
    } else {
      setMessage("Render failed: " + outcome->error, true);
    }
  }
  if (auto outcome = tutorialPanel_.scenarioTask.take()) {
    // A scenario switched (or started again) meanwhile makes this outcome stale.
    if (tutorialPanel_.taskGeneration == tutorialPanel_.scenarioGeneration) {
      if (outcome->value) {
        tutorialPanel_.workerThread = outcome->value->thread;
        if (outcome->value->started) {
          tutorialPanel_.scenario = outcome->value->started;
          tutorialPanel_.scenarioResult.reset();
        }
        if (outcome->value->result) tutorialPanel_.scenarioResult = outcome->value->result;
      } else if (!outcome->cancelled) {
        setMessage(
            (tutorialPanel_.taskIsCheck ? "The check failed: " : "The scenario could not start: ") + outcome->error,
            true);
      }
    }
  }
  if (auto outcome = performance_.errorTask.take()) {
    if (outcome->value) performance_.lastError = *outcome->value;
    else if (!outcome->cancelled) setMessage("Error measurement failed: " + outcome->error, true);
  }
}

}  // namespace vvrt::ui
