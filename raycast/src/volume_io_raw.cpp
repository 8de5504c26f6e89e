// Headerless raw files: the layout comes from the user's hints, a JSON sidecar NAME.raw.json, or
// the file name ("engine_256x256x128_uint8.raw"), in that order of precedence, field by field.
// Reading the voxels is volume_io_common's.
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "json_input.h"
#include "volume_io_common.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

namespace vvrt {

namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// Parses the digits at text[i..]; advances i. False when there are none or they overflow int.
bool parseCount(std::string_view text, std::size_t& i, int& out) {
  const std::size_t start = i;
  while (i < text.size() && isDigit(text[i])) ++i;
  if (i == start) return false;
  const auto [ptr, ec] = std::from_chars(text.data() + start, text.data() + i, out);
  return ec == std::errc() && ptr == text.data() + i;
}

// Type names accepted in file names: parseDType's, plus the C names NRRD uses.
bool parseNameDType(const std::string& token, DType& out) {
  const std::string t = io::lower(token);
  if (parseDType(t, out)) return true;
  if (t == "uchar" || t == "ubyte") {
    out = DType::UInt8;
    return true;
  }
  if (t == "ushort") {
    out = DType::UInt16;
    return true;
  }
  if (t == "short") {
    out = DType::Int16;
    return true;
  }
  return false;
}

}  // namespace

namespace {
// layoutFromFileName, also reporting in `zeroDims` the first "NxNxN" that holds a 0.
bool scanFileName(const std::string& path, glm::ivec3& dims, std::optional<DType>& dtype, std::string* zeroDims);
}  // namespace

bool layoutFromFileName(const std::string& path, glm::ivec3& dims, std::optional<DType>& dtype) {
  return scanFileName(path, dims, dtype, nullptr);
}

namespace {
bool scanFileName(const std::string& path, glm::ivec3& dims, std::optional<DType>& dtype, std::string* zeroDims) {
  const std::string name = std::filesystem::path(path).filename().string();
  const std::string_view text(name);

  // The first "NxNxN" (x or X) not preceded by a digit and not followed by a fourth "xN".
  bool found = false;
  for (std::size_t i = 0; i < text.size() && !found; ++i) {
    if (!isDigit(text[i]) || (i > 0 && isDigit(text[i - 1]))) continue;
    // Not the tail of a longer "NxNxNxN".
    if (i >= 2 && (text[i - 1] == 'x' || text[i - 1] == 'X') && isDigit(text[i - 2])) continue;
    std::size_t j = i;
    int n[3] = {0, 0, 0};
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      if (k > 0) {
        if (j < text.size() && (text[j] == 'x' || text[j] == 'X')) ++j;
        else ok = false;
      }
      ok = ok && parseCount(text, j, n[k]);
    }
    if (!ok) continue;
    if (j + 1 < text.size() && (text[j] == 'x' || text[j] == 'X') && isDigit(text[j + 1])) continue;
    if (n[0] < 1 || n[1] < 1 || n[2] < 1) {
      if (zeroDims != nullptr && zeroDims->empty()) *zeroDims = std::string(text.substr(i, j - i));
      continue;
    }
    dims = glm::ivec3(n[0], n[1], n[2]);
    found = true;
  }
  if (!found) return false;

  // A type token between separators (_ . - space), e.g. "_uint16." or "-float32".
  dtype.reset();
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == '_' || text[i] == '.' || text[i] == '-' || text[i] == ' ') {
      DType t;
      if (i > start && parseNameDType(std::string(text.substr(start, i - start)), t)) {
        dtype = t;
        break;
      }
      start = i + 1;
    }
  }
  return true;
}
}  // namespace

namespace io {

namespace {

using nlohmann::json;

std::string jsonExcerpt(const json& value) {
  return excerpt(value.dump(-1, ' ', false, json::error_handler_t::replace), 60);
}

[[noreturn]] void fieldError(const std::string& sidecar, const std::string& field, const std::string& what,
                             const json& value) {
  fail(sidecar, "field \"" + field + "\" " + what + ", got " + jsonExcerpt(value));
}

// Applies the fields of a NAME.raw.json sidecar on top of the layout. Unknown fields and wrong
// types are errors naming the field.
void applySidecar(const std::string& sidecar, DataLayout& layout, std::optional<glm::ivec3>& dims) {
  const std::uint64_t size = checkReadableFile(sidecar, sidecar);
  if (size > json_input::kMaxFileBytes) {
    fail(sidecar,
         "sidecar is " + std::to_string(size) + " bytes, more than a layout needs (limit 1 MiB, docs/limits.md)");
  }
  json doc;
  try {
    // Read through the loaders' file layer (from memory under loadVolumeFromMemory).
    InputFile file(sidecar, sidecar);
    std::string text(static_cast<std::size_t>(file.size()), '\0');
    text.resize(file.read(text.data(), text.size()));
    doc = json_input::parse(text, sidecar);
  } catch (const SceneError& e) {
    throw VolumeError(e.what());  // a sidecar is part of the volume
  }
  if (!doc.is_object())
    fail(sidecar, "the sidecar must be a JSON object such as {\"dims\": [256, 256, 128], \"dtype\": \"uint8\"}");

  for (const auto& [key, value] : doc.items()) {
    if (key == "dims") {
      if (!value.is_array() || value.size() != 3)
        fieldError(sidecar, key, "must be an array of 3 positive integers", value);
      glm::ivec3 d;
      for (int i = 0; i < 3; ++i) {
        const json& v = value[std::size_t(i)];
        if (!v.is_number_integer()) fieldError(sidecar, key, "must be an array of 3 positive integers", value);
        const bool inRange = v.is_number_unsigned() ? v.get<std::uint64_t>() <= std::uint64_t(INT_MAX)
                                                    : (v.get<std::int64_t>() >= 1 && v.get<std::int64_t>() <= INT_MAX);
        if (!inRange || v.get<std::int64_t>() < 1)
          fieldError(sidecar, key, "must hold integers from 1 to 2147483647", value);
        d[i] = static_cast<int>(v.get<std::int64_t>());
      }
      dims = d;
    } else if (key == "dtype") {
      DType t;
      if (!value.is_string() || !parseDType(value.get<std::string>(), t)) {
        fieldError(sidecar, key, "must be one of \"uint8\", \"uint16\", \"int16\", \"float32\"", value);
      }
      layout.type = sourceTypeOf(t);
    } else if (key == "endian") {
      if (value == "little") layout.bigEndian = false;
      else if (value == "big") layout.bigEndian = true;
      else fieldError(sidecar, key, "must be \"little\" or \"big\"", value);
    } else if (key == "spacing") {
      if (!value.is_array() || value.size() != 3)
        fieldError(sidecar, key, "must be an array of 3 positive numbers", value);
      glm::vec3 s;
      for (int i = 0; i < 3; ++i) {
        const json& v = value[std::size_t(i)];
        if (!v.is_number()) fieldError(sidecar, key, "must be an array of 3 positive numbers", value);
        s[i] = v.get<float>();
        if (!(s[i] > 0.0f) || !std::isfinite(s[i]))
          fieldError(sidecar, key, "must hold positive finite numbers", value);
      }
      layout.spacing = s;
    } else if (key == "range") {
      if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
        fieldError(sidecar, key, "must be an array [low, high] of 2 numbers", value);
      }
      const glm::vec2 r(value[0].get<float>(), value[1].get<float>());
      if (!std::isfinite(r.x) || !std::isfinite(r.y) || !(r.x < r.y))
        fieldError(sidecar, key, "must be finite with low < high", value);
      layout.valueRange = r;
    } else if (key == "up") {
      // The grid direction (index axes x, y, z) that is up in the room (up_axis.h).
      if (!value.is_array() || value.size() != 3)
        fieldError(sidecar, key, "must be an array of 3 numbers (a direction in the grid's x, y, z)", value);
      glm::vec3 u;
      for (int i = 0; i < 3; ++i) {
        const json& v = value[std::size_t(i)];
        if (!v.is_number()) fieldError(sidecar, key, "must be an array of 3 numbers", value);
        u[i] = v.get<float>();
        if (!std::isfinite(u[i])) fieldError(sidecar, key, "must hold finite numbers", value);
      }
      if (!(glm::length(u) > 1e-6f)) fieldError(sidecar, key, "must not be the zero vector", value);
      layout.orientation.up = glm::normalize(u);
    } else {
      fail(sidecar, "unknown field " + excerpt(key) + " (known: dims, dtype, endian, spacing, range, up)");
    }
  }
}

}  // namespace

DataLayout rawLayout(const std::string& path, const VolumeLayoutHints& hints) {
  DataLayout layout;
  layout.dataPath = path;
  layout.dataName = path;
  layout.exactSize = true;  // a headerless file is nothing but voxels

  // Lowest precedence first: the file name, then the sidecar, then the hints.
  std::optional<glm::ivec3> dims;
  glm::ivec3 nameDims;
  std::optional<DType> nameType;
  std::string zeroDims;
  if (scanFileName(path, nameDims, nameType, &zeroDims)) {
    dims = nameDims;
    if (nameType) layout.type = sourceTypeOf(*nameType);
  }
  const std::string sidecar = path + ".json";
  const bool hasSidecar = fileExists(sidecar);
  if (hasSidecar) applySidecar(sidecar, layout, dims);
  if (dims) layout.dims = *dims;
  applyHints(layout, hints, path);
  if (!dims && !hints.dims && !zeroDims.empty()) {
    // A name that states a layout with a zero is a mistake to report, not a name without one.
    fail(path, "the file name gives the dimensions " + excerpt(zeroDims) + ", but each must be at least 1");
  }
  if (!dims && !hints.dims && hasSidecar) {
    fail(sidecar, "the sidecar has no \"dims\" field, and neither the flags nor the file name give the dimensions");
  }
  if (!dims && !hints.dims) {
    fail(path, "a headerless raw file needs its layout: give the dimensions (and type), write a sidecar " +
                   std::filesystem::path(sidecar).filename().string() +
                   " such as {\"dims\": [256, 256, 128], \"dtype\": \"uint8\"}, or name the file like "
                   "name_256x256x128_uint8.raw");
  }
  return layout;
}

}  // namespace io
}  // namespace vvrt
