// The exhibit's strings files (exhibit_strings.h).
#include "vvrt/ui/model/exhibit_strings.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/json_input.h"

namespace vvrt::ui {

const std::vector<std::string>& exhibitUiKeys() {
  static const std::vector<std::string> keys = {
      "language.name",
      "ui.touch_to_start",
      "ui.datasets",
      "ui.methods",
      "ui.cut",
      "ui.rays",
      "ui.story",
      "ui.next",
      "ui.back",
      "ui.story_done",
      "ui.still_there",
      "ui.session_ends",
      "method.accumulate",
      "method.average",
      "method.maximum",
      "method.first",
      "cut.none",
      "cut.front",
      "cut.top",
      "cut.side",
      "operator.title",
      "operator.pin",
      "operator.wrong_pin",
      "operator.quit",
      "operator.reload",
      "operator.stats",
      "operator.close",
      "operator.cancel",
      "station.watching",
      "station.next_turn",
      "station.wait_turn",
      "station.put_on",
      "station.resting",
  };
  return keys;
}

ExhibitStrings::ExhibitStrings(std::map<std::string, std::map<std::string, std::string>> texts,
                               std::vector<std::string> order)
    : texts_(std::move(texts)), order_(std::move(order)) {
  if (order_.empty())
    for (const auto& [language, _] : texts_) order_.push_back(language);
  if (!order_.empty()) language_ = order_.front();
}

ExhibitStrings ExhibitStrings::load(const std::string& dir, const std::vector<std::string>& languages) {
  std::map<std::string, std::map<std::string, std::string>> texts;
  for (const std::string& language : languages) {
    const std::string path = (std::filesystem::path(dir) / (language + ".json")).string();
    const nlohmann::json j = json_input::parse(json_input::readFile(path, "strings file"), path);
    if (!j.is_object()) throw SceneError(path + ": must be an object of key → text");
    std::map<std::string, std::string>& t = texts[language];
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!it.value().is_string()) throw SceneError(path + ": field '" + it.key() + "' must be a string");
      t[it.key()] = it.value().get<std::string>();
    }
  }
  return ExhibitStrings(std::move(texts), languages);
}

void ExhibitStrings::setLanguage(const std::string& language) {
  for (const std::string& l : order_)
    if (l == language) language_ = language;
}

bool ExhibitStrings::has(const std::string& key, const std::string& language) const {
  const auto t = texts_.find(language);
  return t != texts_.end() && t->second.count(key) != 0;
}

const std::string& ExhibitStrings::text(const std::string& key) const {
  if (const auto t = texts_.find(language_); t != texts_.end())
    if (const auto k = t->second.find(key); k != t->second.end()) return k->second;
  for (const std::string& l : order_) {
    const auto t = texts_.find(l);
    if (t == texts_.end()) continue;
    if (const auto k = t->second.find(key); k != t->second.end()) return k->second;
  }
  return key;
}

std::string ExhibitStrings::text(const std::string& key, long long n) const {
  std::string s = text(key);
  for (std::size_t p = s.find("{n}"); p != std::string::npos; p = s.find("{n}", p)) s.replace(p, 3, std::to_string(n));
  return s;
}

std::vector<std::string> ExhibitStrings::missing(const std::vector<std::string>& keys) const {
  std::vector<std::string> out;
  for (const std::string& l : order_)
    for (const std::string& k : keys)
      if (!k.empty() && !has(k, l)) out.push_back(l + ": " + k);
  return out;
}

}  // namespace vvrt::ui
