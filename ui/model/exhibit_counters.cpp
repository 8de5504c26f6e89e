// The exhibit's daily counters (exhibit_counters.h).
#include "vvrt/ui/model/exhibit_counters.h"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace vvrt::ui {

ExhibitDailyCounters::ExhibitDailyCounters(std::string day) : day_(std::move(day)) {}

void ExhibitDailyCounters::sessionEnded(double seconds, bool byLimit) {
  ++sessions_;
  if (std::isfinite(seconds) && seconds > 0) sessionSeconds_ += seconds;
  ++(byLimit ? limitEnds_ : idleEnds_);
}

void ExhibitDailyCounters::frame(double ms) {
  if (!std::isfinite(ms) || ms < 0) return;
  ++frames_;
  ++bins_[std::size_t(std::min(double(kBins), std::floor(ms)))];
}

double ExhibitDailyCounters::framePercentile(double p) const {
  if (frames_ == 0) return 0.0;
  const double want = std::clamp(p, 0.0, 1.0) * double(frames_);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (double(seen) >= want && seen > 0) return double(i + 1);
  }
  return double(kBins + 1);
}

nlohmann::json ExhibitDailyCounters::toJson() const {
  nlohmann::json bins = nlohmann::json::object();  // sparse: only the bins with frames
  for (std::size_t i = 0; i < bins_.size(); ++i)
    if (bins_[i] > 0) bins[std::to_string(i)] = bins_[i];
  return {{"day", day_},
          {"starts", starts_},
          {"restarts", std::max(0, starts_ - 1)},
          {"sessions", sessions_},
          {"mean_session_seconds", meanSessionSeconds()},
          {"visitor_seconds", sessionSeconds_},
          {"ended_idle", idleEnds_},
          {"ended_limit", limitEnds_},
          {"frames", frames_},
          {"frame_ms", {{"p50", framePercentile(0.5)}, {"p90", framePercentile(0.9)}, {"p99", framePercentile(0.99)}}},
          {"frame_ms_bins", bins}};
}

bool ExhibitDailyCounters::continueFrom(const nlohmann::json& j) {
  try {
    if (!j.is_object() || j.value("day", std::string()) != day_) return false;
    ExhibitDailyCounters c(day_);
    c.starts_ = j.at("starts").get<int>();
    c.sessions_ = j.at("sessions").get<int>();
    c.sessionSeconds_ = j.at("visitor_seconds").get<double>();
    c.idleEnds_ = j.at("ended_idle").get<int>();
    c.limitEnds_ = j.at("ended_limit").get<int>();
    for (auto it = j.at("frame_ms_bins").begin(); it != j.at("frame_ms_bins").end(); ++it) {
      const long bin = std::stol(it.key());
      if (bin < 0 || bin > kBins) return false;
      c.bins_[std::size_t(bin)] = it.value().get<std::uint64_t>();
      c.frames_ += c.bins_[std::size_t(bin)];
    }
    if (c.starts_ < 0 || c.sessions_ < 0 || !(c.sessionSeconds_ >= 0)) return false;
    *this = c;
    return true;
  } catch (const std::exception&) {
    return false;  // not ours, or damaged: start the day's counts afresh
  }
}

std::string utcDay() {
  const std::time_t t = std::time(nullptr);
  char day[16];
  std::strftime(day, sizeof day, "%Y-%m-%d", std::gmtime(&t));
  return day;
}

}  // namespace vvrt::ui
