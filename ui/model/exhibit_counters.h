// The exhibit's daily counters (docs/exhibit.md): per calendar day (UTC) the program's starts
// (and so its restarts), the visitors' sessions and their mean length, how they ended, and
// frame-time percentiles. Kept as JSON, one file a day; a start on a day that already has a file
// goes on counting in it. Frame times go into 1 ms bins (up to 2 s, then one overflow bin), so a
// day of frames costs a few KiB, not a list of millions. No GL, no clock: the caller gives the
// day and the figures.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace vvrt::ui {

class ExhibitDailyCounters {
 public:
  explicit ExhibitDailyCounters(std::string day = {});  // "YYYY-MM-DD"
  // Counts on from a file of the same day (other days' files are not merged: returns false).
  // Throws nothing: a file that is not the counters' JSON is ignored (false), so a damaged file
  // never stops the exhibit.
  bool continueFrom(const nlohmann::json& saved);

  const std::string& day() const { return day_; }
  void start() { ++starts_; }
  void sessionEnded(double seconds, bool byLimit);
  void frame(double ms);

  int starts() const { return starts_; }
  int sessions() const { return sessions_; }
  double meanSessionSeconds() const { return sessions_ > 0 ? sessionSeconds_ / sessions_ : 0.0; }
  std::uint64_t frames() const { return frames_; }
  // The frame time below which fraction p of the day's frames lie (the bin's upper edge, ms).
  double framePercentile(double p) const;

  nlohmann::json toJson() const;

 private:
  static constexpr int kBins = 2000;  // 1 ms each; the last counts everything slower
  std::string day_;
  int starts_ = 0, sessions_ = 0, idleEnds_ = 0, limitEnds_ = 0;
  double sessionSeconds_ = 0;
  std::uint64_t frames_ = 0;
  std::array<std::uint64_t, kBins + 1> bins_{};
};

// Today's date in UTC, "YYYY-MM-DD".
std::string utcDay();

}  // namespace vvrt::ui
