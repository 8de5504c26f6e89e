// The exhibit's headset station on the screen (docs/exhibit.md): the headset's state followed
// into the session's modes, the wearer's view for the queue with its captions, and the line in
// attract mode that says the headset is there (or resting). The headset itself is xr/'s; the app
// joins the two (app/commands/exhibit_station.h).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "vvrt/ui/exhibit_band.h"
#include "vvrt/ui/exhibit_extension.h"

namespace vvrt::ui {

namespace {

// "1:20": whole minutes and seconds, rounded up (the queue reads a clock, not a number of seconds).
std::string minutesSeconds(double seconds) {
  const long whole = std::max(0L, long(std::ceil(seconds)));
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", whole / 60, whole % 60);
  return text;
}

std::string replaced(std::string text, const std::string& field, const std::string& value) {
  for (std::size_t at = text.find(field); at != std::string::npos; at = text.find(field, at + value.size()))
    text.replace(at, field.size(), value);
  return text;
}

}  // namespace

void ExhibitExtension::followHeadset() {
  if (!options_.headset) return;
  const ExhibitHeadsetState now = options_.headset();
  if (now.worn != headset_.worn) {
    say(now.worn ? "headset: put on" : "headset: taken off");
    if (now.worn) ++counters_.headsetPutOn;
  }
  headset_ = now;
  session_->headsetWorn(now.worn);
}

bool ExhibitExtension::mirrorShown() const {
  return options_.headset && headset_.worn && session_->mode() == ExhibitMode::Visitor;
}

void ExhibitExtension::drawStation(glm::vec2 display) {
  // For the queue: what the wearer sees (the mirror under it), and when the next turn comes.
  const ExhibitStrings& s = options_.strings;
  bandText(medium_, s.text("station.watching"), {display.x * 0.5f, display.y * 0.07f});
  const double limit = session_->timeouts().sessionLimitSeconds;
  const std::string turn =
      limit > 0 ? replaced(s.text("station.next_turn"), "{t}", minutesSeconds(limit - session_->sessionSeconds()))
                : s.text("station.wait_turn");
  bandText(medium_, turn, {display.x * 0.5f, display.y * 0.92f});
}

void ExhibitExtension::drawStationInvite(glm::vec2 display) {
  // Between the shot's caption (0.80) and "Touch the screen" (0.92).
  if (!options_.headset) return;
  const ExhibitStrings& s = options_.strings;
  if (headset_.running) bandText(medium_, s.text("station.put_on"), {display.x * 0.5f, display.y * 0.865f});
  else if (options_.config->headset == ExhibitHeadset::Required)
    bandText(medium_, s.text("station.resting"), {display.x * 0.5f, display.y * 0.865f});
}

}  // namespace vvrt::ui
