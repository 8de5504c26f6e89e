#include "vvrt/ui/model/datasets.h"

#include <filesystem>
#include <map>

namespace vvrt::ui {

namespace {
struct Entry {
  const char* name;
  const char* description;
};

// Keyed by file name (bundled, assets/volumes/NOTICE.md) or by builtin name.
const std::map<std::string, Entry>& labels() {
  static const std::map<std::string, Entry> m = {
      {"mni152_t1_197x233x189_uint8.nii.gz",
       {"Brain MRI (T1)", "an adult head scanned by MRI (the MNI152 template): skin, skull and brain"}},
      {"mni152_gm_197x233x189.nii.gz",
       {"Brain grey matter", "where the grey matter of the same brain is: the folded surface of the cortex"}},
      {"sphere", {"Sphere", "a solid ball of one density: the simplest volume, every ray sees the same"}},
      {"shells", {"Nested shells", "three spheres inside each other at three densities: try the transfer function"}},
      {"buckyball", {"Buckyball", "the C60 molecule: 60 atoms and the bonds between them"}},
      {"head-phantom", {"Head phantom", "the Shepp-Logan test head made of ellipsoids, as in CT research"}},
      {"marschner-lobb",
       {"Marschner-Lobb", "a wavy test signal that shows how well interpolation rebuilds fine detail"}},
  };
  return m;
}
}  // namespace

DatasetLabel datasetLabel(const std::string& source) {
  const std::string builtin = "builtin:";
  const bool isBuiltin = source.rfind(builtin, 0) == 0;
  const std::string key = isBuiltin ? source.substr(builtin.size()) : std::filesystem::path(source).filename().string();
  const auto it = labels().find(key);
  if (it == labels().end()) return {isBuiltin ? source : key, "", false};
  return {it->second.name, it->second.description, true};
}

}  // namespace vvrt::ui
