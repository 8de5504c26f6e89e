#include "vvrt/ui/model/volume_facts.h"

#include <cmath>
#include <cstdio>

namespace vvrt::ui {

namespace {

std::string num(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", double(v));
  return b;
}

}  // namespace

std::string rasDirection(const glm::vec3& axis) {
  int best = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(axis[i]) > std::abs(axis[best])) best = i;
  }
  // More than about 8 degrees off every anatomical axis: say so rather than round it.
  if (std::abs(axis[best]) < 0.99f) return "oblique";
  static const char* const kPositive[] = {"R", "A", "S"};
  static const char* const kNegative[] = {"L", "P", "I"};
  return axis[best] > 0 ? kPositive[best] : kNegative[best];
}

std::string seriesLine(const VolumeFileInfo::Series& s) {
  std::string line = s.modality;
  if (!s.description.empty()) line += (line.empty() ? "\"" : " \"") + s.description + "\"";
  if (!line.empty()) line += ", ";
  line += std::to_string(s.slices) + (s.slices == 1 ? " slice of " : " slices of ") + std::to_string(s.size.x) + "x" +
          std::to_string(s.size.y);
  return line;
}

std::vector<std::string> volumeFacts(const VolumeFileInfo& info) {
  std::vector<std::string> lines;
  std::string head = info.format;
  if (!info.description.empty()) head += ": " + info.description;
  if (info.format == "DICOM" && info.chosenSeries < 0 && info.series.size() > 1) {
    lines.push_back(head + ", " + std::to_string(info.series.size()) + " series in the folder; pick one below");
    return lines;
  }
  lines.push_back(head);
  const glm::ivec3 d = info.dims;
  lines.push_back(std::to_string(d.x) + " x " + std::to_string(d.y) + " x " + std::to_string(d.z) + " voxels, " +
                  info.type);
  lines.push_back("spacing " + num(info.spacing.x) + " x " + num(info.spacing.y) + " x " + num(info.spacing.z));
  if (info.orientation.known) {
    const auto& o = info.orientation;
    if (o.space == "RAS") {
      lines.push_back("axes point " + rasDirection(o.axes[0]) + ", " + rasDirection(o.axes[1]) + ", " +
                      rasDirection(o.axes[2]) + " (RAS, from " + o.source + ")");
    } else {
      lines.push_back("oriented in " + o.space + " (from " + o.source + ")");
    }
  } else {
    lines.push_back("no orientation in the file");
  }
  if (info.frames > 1)
    lines.push_back(std::to_string(info.frames) + " volumes (4-D): the Frame slider steps through them");
  if (info.format == "DICOM" && info.series.size() > 1)
    lines.push_back("series " + std::to_string(info.chosenSeries + 1) + " of " + std::to_string(info.series.size()) +
                    " in the folder");
  return lines;
}

}  // namespace vvrt::ui
