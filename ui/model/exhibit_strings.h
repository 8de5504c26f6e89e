// The visitor-facing texts of the exhibit, one strings file per language (LANG.json in the
// config's strings folder: a flat object of key → text, docs/exhibit.md). A key missing in a
// language falls back to the first language that has it (English is the fallback shipped), and
// a key no language has shows as the key itself, so a visitor never sees an empty button; both
// are reported once, for the log. "{n}" in a text is replaced by the number given (countdowns).
// No GL, no ImGui.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace vvrt::ui {

class ExhibitStrings {
 public:
  // Reads DIR/LANG.json for each language (the first is the fallback). Throws SceneError for a
  // file that is missing or not a flat object of strings (the exhibit's own files: a broken one
  // is the installer's error, said at start).
  static ExhibitStrings load(const std::string& dir, const std::vector<std::string>& languages);
  // From texts already parsed (tests): language → key → text.
  explicit ExhibitStrings(std::map<std::string, std::map<std::string, std::string>> texts = {},
                          std::vector<std::string> order = {});

  void setLanguage(const std::string& language);  // one of languages(); others are ignored
  const std::string& language() const { return language_; }
  const std::vector<std::string>& languages() const { return order_; }

  // The text of `key` in the current language (fallbacks as above).
  const std::string& text(const std::string& key) const;
  std::string text(const std::string& key, long long n) const;  // with "{n}" replaced
  bool has(const std::string& key, const std::string& language) const;

  // Keys that `keys` names but a language lacks: "de: caption.brain" (for the log at start).
  std::vector<std::string> missing(const std::vector<std::string>& keys) const;

 private:
  std::map<std::string, std::map<std::string, std::string>> texts_;
  std::vector<std::string> order_;
  std::string language_;
};

// The keys the visitor UI itself uses (buttons, captions of the modes, the operator's menu):
// every strings file shipped holds each of them (tests check en.json and de.json).
const std::vector<std::string>& exhibitUiKeys();

}  // namespace vvrt::ui
