// The exhibit's modes and timers (docs/exhibit.md): attract mode while nobody is there, visitor
// mode from the first input, an idle timeout that fades back to attract mode and resets
// everything, an optional session limit, the countdowns before either, and the operator's PIN
// pad and menu behind a key chord. Time comes from an ExhibitClock, so tests (and the soak test)
// run hours in milliseconds. No GL, no ImGui, no input devices: the caller reports what happened.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vvrt/ui/model/exhibit_config.h"

namespace vvrt::ui {

// Seconds since some start; monotonic.
class ExhibitClock {
 public:
  virtual ~ExhibitClock() = default;
  virtual double now() const = 0;
};

// The steady clock of the machine (std::chrono::steady_clock).
class SteadyExhibitClock final : public ExhibitClock {
 public:
  double now() const override;
};

// A clock that moves only when told (tests, the soak test, --frames runs at 30 fps of time).
class ManualExhibitClock final : public ExhibitClock {
 public:
  double now() const override { return t_; }
  void advance(double seconds) {
    if (seconds > 0) t_ += seconds;
  }

 private:
  double t_ = 0.0;
};

enum class ExhibitMode {
  Attract,  // the tour runs; any input starts a visitor's session
  Visitor,  // the simplified interface
};
const char* toString(ExhibitMode mode);

// What happened, for the caller to act on (reset the scene, count, quit) and for the log.
struct ExhibitEvent {
  enum class Kind {
    SessionStarted,  // attract → visitor
    SessionEnded,    // visitor → attract (after the fade): reset everything now
    OperatorOpened,  // the right PIN
    PinRejected,
    Quit,    // the operator's menu
    Reload,  // the operator's menu: read the config again
  };
  Kind kind;
  double at = 0;              // the clock's time
  double sessionSeconds = 0;  // SessionEnded: how long it lasted
  std::string reason;         // SessionEnded: "idle" or "limit"
};
const char* toString(ExhibitEvent::Kind kind);

class ExhibitSession {
 public:
  ExhibitSession(const ExhibitTimeouts& timeouts, std::string pin, const ExhibitClock& clock);

  // Call once a frame: runs the timers (the idle timeout, the session limit, the fades).
  void update();
  // Any touch, click, key or wheel of a visitor (not the operator's chord, not keys typed into
  // the PIN pad): starts a session in attract mode, keeps one going in visitor mode, and stops a
  // fade that an idle timeout began (a session that reached its limit ends regardless, and the
  // next starts only kLimitHoldOffSeconds after it ended: the same hands touching on do not
  // begin a new session at once).
  void visitorInput();
  // The headset station (docs/exhibit.md): call every frame with whether the headset is worn (its
  // session FOCUSED). Putting it on is a visitor's input (it starts a session in attract mode);
  // while it is worn the session is kept going as by input every frame (the idle timeout runs
  // from when it was taken off; the session limit ends a session regardless). A session that the
  // limit ended while the headset stayed on does not start again until it has been taken off and
  // put on again (or the screen is touched): the same wearer does not hold the station.
  void headsetWorn(bool worn);
  bool headsetOn() const { return headsetWorn_; }

  ExhibitMode mode() const { return mode_; }
  // How dark the screen is (0: clear, 1: black): the fade out of visitor mode and into attract.
  double fade() const;
  // Seconds since attract mode began (the tour's clock); 0 in visitor mode.
  double attractSeconds() const;
  // Seconds since this visitor's session started; 0 in attract mode.
  double sessionSeconds() const;

  // The countdown to show in visitor mode: which and how many whole seconds are left.
  struct Countdown {
    enum class Kind { Idle, Limit } kind;
    int secondsLeft;
  };
  std::optional<Countdown> countdown() const;

  // The operator: the chord opens the PIN pad (in either mode); digits go to the pad.
  void operatorChord();
  // The same by touch alone (a station may have no keyboard): a press held kCornerHoldSeconds in
  // the screen's top-left corner. Call every frame with whether a finger or button is down there
  // now; a press that leaves the corner or lifts early starts over.
  void cornerHeld(bool down);
  void pinDigit(char digit);
  void pinBackspace();
  void closeOperator();     // the pad's Cancel, the menu's Close
  void operatorActivity();  // a touch or click while the pad or menu is open: it stays open
  bool pinPadOpen() const { return pinPad_; }
  bool operatorMenuOpen() const { return menu_; }
  std::size_t pinLength() const { return typed_.size(); }  // digits typed (shown as dots)
  bool pinLocked() const;                                  // too many wrong PINs: the pad stays shut a while
  void requestQuit();                                      // the menu's items (only while it is open)
  void requestReload();

  // Events since the last call, in order.
  std::vector<ExhibitEvent> takeEvents();

  // Counters since construction (the operator's stats, the daily counters).
  int sessions() const { return sessions_; }
  double visitorSecondsTotal() const { return visitorSeconds_; }
  const ExhibitTimeouts& timeouts() const { return timeouts_; }

  // Wrong PINs in a row before the pad locks, and for how long.
  static constexpr int kMaxPinTries = 5;
  static constexpr double kPinLockSeconds = 60.0;
  // The PIN pad or menu closes itself after this long without a key (a visitor who found the
  // chord by chance is not left with a keypad).
  static constexpr double kOperatorIdleSeconds = 30.0;
  static constexpr double kLimitHoldOffSeconds = 8.0;
  static constexpr double kCornerHoldSeconds = 3.0;

 private:
  void endSession(const std::string& reason);
  void emit(ExhibitEvent::Kind kind, double sessionSeconds = 0, std::string reason = {});

  ExhibitTimeouts timeouts_;
  std::string pin_;
  const ExhibitClock& clock_;
  ExhibitMode mode_ = ExhibitMode::Attract;
  double attractStart_ = 0, sessionStart_ = 0, lastInput_ = 0;
  // The fade out of visitor mode (since fadeOutStart_, because of fadeReason_), then into attract.
  std::optional<double> fadeOutStart_;
  std::string fadeReason_;
  bool fadeIn_ = false;
  double holdOffUntil_ = -1.0;  // after a session limit: input starts no session before this
  bool headsetWorn_ = false;
  bool pinPad_ = false, menu_ = false;
  std::string typed_;
  int wrongTries_ = 0;
  double lockedUntil_ = -1.0, operatorLastKey_ = 0;
  std::optional<double> cornerSince_;  // the corner press began then
  bool cornerUsed_ = false;            // this press opened the pad: it opens nothing more
  std::vector<ExhibitEvent> events_;
  int sessions_ = 0;
  double visitorSeconds_ = 0;
};

}  // namespace vvrt::ui
