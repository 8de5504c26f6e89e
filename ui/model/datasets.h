// How the dataset list names a volume: a friendly name and one line saying what it is, for the
// bundled files and the procedural builtins; any other file goes by its file name.
#pragma once

#include <string>

namespace vvrt::ui {

struct DatasetLabel {
  std::string name;         // "Brain MRI (T1)"
  std::string description;  // one line: what it shows and why it is in the list
  bool known = false;       // a bundled file or a builtin (else: the file name, no description)
};

// `source`: a path (the folder does not count) or "builtin:NAME".
DatasetLabel datasetLabel(const std::string& source);

}  // namespace vvrt::ui
