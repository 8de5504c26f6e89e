// The exhibit's modes and timers (exhibit_session.h).
#include "vvrt/ui/model/exhibit_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace vvrt::ui {

double SteadyExhibitClock::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* toString(ExhibitMode mode) {
  switch (mode) {
    case ExhibitMode::Attract: return "attract";
    case ExhibitMode::Visitor: return "visitor";
  }
  return "?";
}

const char* toString(ExhibitEvent::Kind kind) {
  switch (kind) {
    case ExhibitEvent::Kind::SessionStarted: return "session started";
    case ExhibitEvent::Kind::SessionEnded: return "session ended";
    case ExhibitEvent::Kind::OperatorOpened: return "operator menu opened";
    case ExhibitEvent::Kind::PinRejected: return "wrong PIN";
    case ExhibitEvent::Kind::Quit: return "quit";
    case ExhibitEvent::Kind::Reload: return "reload";
  }
  return "?";
}

ExhibitSession::ExhibitSession(const ExhibitTimeouts& timeouts, std::string pin, const ExhibitClock& clock)
    : timeouts_(timeouts), pin_(std::move(pin)), clock_(clock) {
  attractStart_ = clock_.now();
}

void ExhibitSession::emit(ExhibitEvent::Kind kind, double sessionSeconds, std::string reason) {
  events_.push_back({kind, clock_.now(), sessionSeconds, std::move(reason)});
}

std::vector<ExhibitEvent> ExhibitSession::takeEvents() {
  std::vector<ExhibitEvent> out;
  out.swap(events_);
  return out;
}

void ExhibitSession::update() {
  const double now = clock_.now();
  if ((pinPad_ || menu_) && now - operatorLastKey_ >= kOperatorIdleSeconds) closeOperator();
  if (fadeIn_ && now - attractStart_ >= timeouts_.fadeSeconds) fadeIn_ = false;
  if (mode_ != ExhibitMode::Visitor) return;
  // The operator at work holds the visitor's timers.
  if (pinPad_ || menu_) {
    lastInput_ = now;
    return;
  }
  if (fadeOutStart_) {
    if (now - *fadeOutStart_ >= timeouts_.fadeSeconds) endSession(fadeReason_);
    return;
  }
  if (timeouts_.sessionLimitSeconds > 0 && now - sessionStart_ >= timeouts_.sessionLimitSeconds) {
    fadeOutStart_ = now;
    fadeReason_ = "limit";
  } else if (now - lastInput_ >= timeouts_.idleSeconds) {
    fadeOutStart_ = now;
    fadeReason_ = "idle";
  }
  if (fadeOutStart_ && timeouts_.fadeSeconds <= 0) endSession(fadeReason_);
}

void ExhibitSession::endSession(const std::string& reason) {
  const double now = clock_.now();
  const double lasted = now - sessionStart_;
  visitorSeconds_ += lasted;
  mode_ = ExhibitMode::Attract;
  attractStart_ = now;
  fadeIn_ = timeouts_.fadeSeconds > 0;
  fadeOutStart_.reset();
  if (reason == "limit") holdOffUntil_ = now + kLimitHoldOffSeconds;
  emit(ExhibitEvent::Kind::SessionEnded, lasted, reason);
}

void ExhibitSession::visitorInput() {
  const double now = clock_.now();
  if (mode_ == ExhibitMode::Attract) {
    if (now < holdOffUntil_) return;
    mode_ = ExhibitMode::Visitor;
    sessionStart_ = lastInput_ = now;
    fadeIn_ = false;
    ++sessions_;
    emit(ExhibitEvent::Kind::SessionStarted);
    return;
  }
  lastInput_ = now;
  // Someone is still there: the idle fade stops; the session limit's does not.
  if (fadeOutStart_ && fadeReason_ == "idle") fadeOutStart_.reset();
}

void ExhibitSession::headsetWorn(bool worn) {
  const bool putOn = worn && !headsetWorn_;
  headsetWorn_ = worn;
  if (putOn) {
    visitorInput();
    return;
  }
  // Worn: someone is there, as a touch every frame would say; but never a new session (a limit
  // that ended one under the same headset needs it off and on again).
  if (worn && mode_ == ExhibitMode::Visitor) visitorInput();
}

double ExhibitSession::fade() const {
  const double now = clock_.now();
  if (timeouts_.fadeSeconds <= 0) return 0.0;
  if (fadeOutStart_) return std::clamp((now - *fadeOutStart_) / timeouts_.fadeSeconds, 0.0, 1.0);
  if (fadeIn_) return std::clamp(1.0 - (now - attractStart_) / timeouts_.fadeSeconds, 0.0, 1.0);
  return 0.0;
}

double ExhibitSession::attractSeconds() const {
  return mode_ == ExhibitMode::Attract ? std::max(0.0, clock_.now() - attractStart_) : 0.0;
}

double ExhibitSession::sessionSeconds() const {
  return mode_ == ExhibitMode::Visitor ? std::max(0.0, clock_.now() - sessionStart_) : 0.0;
}

std::optional<ExhibitSession::Countdown> ExhibitSession::countdown() const {
  if (mode_ != ExhibitMode::Visitor || pinPad_ || menu_ || timeouts_.countdownSeconds <= 0) return std::nullopt;
  const double now = clock_.now();
  std::optional<Countdown> best;
  const auto consider = [&](Countdown::Kind kind, double left) {
    if (left > timeouts_.countdownSeconds) return;
    const int whole = std::max(0, int(std::ceil(left)));
    if (!best || whole < best->secondsLeft) best = Countdown{kind, whole};
  };
  if (timeouts_.sessionLimitSeconds > 0)
    consider(Countdown::Kind::Limit, timeouts_.sessionLimitSeconds - (now - sessionStart_));
  if (!fadeOutStart_ || fadeReason_ == "idle")
    consider(Countdown::Kind::Idle, timeouts_.idleSeconds - (now - lastInput_));
  return best;
}

bool ExhibitSession::pinLocked() const { return clock_.now() < lockedUntil_; }

void ExhibitSession::operatorChord() {
  if (menu_ || pinPad_ || pinLocked()) return;
  pinPad_ = true;
  typed_.clear();
  operatorLastKey_ = clock_.now();
}

void ExhibitSession::cornerHeld(bool down) {
  if (!down) {
    cornerSince_.reset();
    cornerUsed_ = false;
    return;
  }
  const double now = clock_.now();
  if (!cornerSince_) cornerSince_ = now;
  if (cornerUsed_ || now - *cornerSince_ < kCornerHoldSeconds) return;
  cornerUsed_ = true;
  operatorChord();
}

void ExhibitSession::pinDigit(char digit) {
  if (!pinPad_ || digit < '0' || digit > '9') return;
  operatorLastKey_ = clock_.now();
  typed_.push_back(digit);
  if (typed_.size() < pin_.size()) return;
  if (typed_ == pin_) {
    pinPad_ = false;
    menu_ = true;
    wrongTries_ = 0;
    emit(ExhibitEvent::Kind::OperatorOpened);
  } else {
    emit(ExhibitEvent::Kind::PinRejected);
    if (++wrongTries_ >= kMaxPinTries) {
      lockedUntil_ = clock_.now() + kPinLockSeconds;
      wrongTries_ = 0;
      pinPad_ = false;
    }
  }
  typed_.clear();
}

void ExhibitSession::pinBackspace() {
  if (!pinPad_) return;
  operatorLastKey_ = clock_.now();
  if (!typed_.empty()) typed_.pop_back();
}

void ExhibitSession::operatorActivity() {
  if (pinPad_ || menu_) operatorLastKey_ = clock_.now();
}

void ExhibitSession::closeOperator() {
  pinPad_ = menu_ = false;
  typed_.clear();
  lastInput_ = clock_.now();
}

void ExhibitSession::requestQuit() {
  if (menu_) emit(ExhibitEvent::Kind::Quit);
}

void ExhibitSession::requestReload() {
  if (menu_) emit(ExhibitEvent::Kind::Reload);
}

}  // namespace vvrt::ui
