// NRRD headers (http://teem.sourceforge.net/nrrd/format.html): attached (.nrrd, data after the
// first empty line) and detached (.nhdr with "data file:"), encodings raw and gzip, 3-D scalar
// volumes of uchar / ushort / short / float. Only the fields that shape the voxels are read;
// the others (content, kinds, space origin, ...) are accepted and ignored, as are key:=value
// pairs. Errors name the file and the header line.
#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "volume_io_common.h"
#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// "unsigned  short int" → "unsigned short int"
std::string normaliseSpaces(std::string_view s) {
  std::string out;
  for (std::string_view w : words(s)) {
    if (!out.empty()) out += ' ';
    out += w;
  }
  return out;
}

bool parseInteger(std::string_view s, std::int64_t& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool parseReal(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool parseNrrdType(const std::string& name, SourceType& out) {
  // NRRD's type names and their aliases (format.html "type").
  if (name == "uchar" || name == "unsigned char" || name == "uint8" || name == "uint8_t") {
    out = SourceType::UInt8;
    return true;
  }
  if (name == "ushort" || name == "unsigned short" || name == "unsigned short int" || name == "uint16" ||
      name == "uint16_t") {
    out = SourceType::UInt16;
    return true;
  }
  if (name == "short" || name == "short int" || name == "signed short" || name == "signed short int" ||
      name == "int16" || name == "int16_t") {
    out = SourceType::Int16;
    return true;
  }
  if (name == "float") {
    out = SourceType::Float32;
    return true;
  }
  return false;
}

struct Header {
  std::string path;
  std::optional<int> dimension;
  int dimensionLine = 0;
  std::optional<SourceType> type;
  std::optional<std::string> encoding;
  int encodingLine = 0;
  std::optional<bool> bigEndian;
  std::optional<std::vector<std::int64_t>> sizes;
  int sizesLine = 0;
  std::optional<std::vector<double>> spacings;  // NaN: not given for that axis
  int spacingsLine = 0;
  std::optional<std::vector<double>> directionLengths;  // NaN: "none"
  int directionsLine = 0;
  std::optional<int> spaceDimension;  // from "space" or "space dimension" (before "space directions")
  std::optional<std::string> dataFile;
  int dataFileLine = 0;
  std::int64_t byteSkip = 0;
  std::int64_t lineSkip = 0;
  std::uint64_t dataStart = 0;  // attached data: the byte after the empty line
  bool headerEnded = false;     // an empty line ended the header
};

[[noreturn]] void lineError(const Header& h, int line, const std::string& what) {
  fail(h.path + ":" + std::to_string(line), what);
}

void parseField(Header& h, int line, const std::string& field, std::string_view value) {
  auto err = [&](const std::string& what) { lineError(h, line, "field '" + field + "': " + what); };
  if (field == "dimension") {
    std::int64_t d = 0;
    if (!parseInteger(value, d) || d < 1) err("not a positive integer: " + excerpt(value));
    if (d != 3) err("dimension " + std::to_string(d) + " is not supported (only 3-D volumes)");
    h.dimension = 3;
    h.dimensionLine = line;
  } else if (field == "type") {
    SourceType t;
    const std::string name = lower(normaliseSpaces(value));
    if (!parseNrrdType(name, t)) {
      err("type " + excerpt(value) + " is not supported (uchar, ushort, short and float are)");
    }
    h.type = t;
  } else if (field == "encoding") {
    const std::string e = lower(std::string(value));
    if (e == "raw") h.encoding = "raw";
    else if (e == "gzip" || e == "gz") h.encoding = "gzip";
    else err("encoding " + excerpt(value) + " is not supported (raw and gzip are)");
    h.encodingLine = line;
  } else if (field == "endian") {
    const std::string e = lower(std::string(value));
    if (e == "little") h.bigEndian = false;
    else if (e == "big") h.bigEndian = true;
    else err("must be 'little' or 'big', got " + excerpt(value));
  } else if (field == "sizes") {
    std::vector<std::int64_t> sizes;
    for (std::string_view w : words(value)) {
      std::int64_t n = 0;
      if (!parseInteger(w, n) || n < 1 || n > INT_MAX)
        err("size " + excerpt(w) + " is not an integer from 1 to 2147483647");
      sizes.push_back(n);
    }
    if (sizes.empty()) err("no sizes given");
    h.sizes = std::move(sizes);
    h.sizesLine = line;
  } else if (field == "spacings") {
    std::vector<double> spacings;
    for (std::string_view w : words(value)) {
      double s = 0.0;
      if (!parseReal(w, s)) err("spacing " + excerpt(w) + " is not a number");
      // NaN means "unknown" (format.html); a negative spacing only flips the axis.
      if (!std::isnan(s) && (std::isinf(s) || s == 0.0)) err("spacing " + excerpt(w) + " must be non-zero and finite");
      spacings.push_back(std::isnan(s) ? s : std::fabs(s));
    }
    h.spacings = std::move(spacings);
    h.spacingsLine = line;
  } else if (field == "space directions") {
    // "(a,b,c) (d,e,f) none ...": one vector per axis; its length is the spacing.
    std::vector<double> lengths;
    std::size_t i = 0;
    while (i < value.size()) {
      while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
      if (i >= value.size()) break;
      if (value.substr(i, 4) == "none") {
        lengths.push_back(std::nan(""));
        i += 4;
        continue;
      }
      if (value[i] != '(') err("expected a vector '(x,y,z)' or 'none' at " + excerpt(value.substr(i)));
      const std::size_t close = value.find(')', i);
      if (close == std::string_view::npos) err("vector without ')' at " + excerpt(value.substr(i)));
      std::string_view inner = value.substr(i + 1, close - i - 1);
      double sum = 0.0;
      int components = 0;
      while (true) {
        const std::size_t comma = inner.find(',');
        const std::string_view part = trim(inner.substr(0, comma));
        double c = 0.0;
        if (!parseReal(part, c) || !std::isfinite(c))
          err("vector component " + excerpt(part) + " is not a finite number");
        sum += c * c;
        ++components;
        if (comma == std::string_view::npos) break;
        inner.remove_prefix(comma + 1);
      }
      // Every vector lives in the world space: as many components as it has dimensions.
      const int expected = h.spaceDimension.value_or(3);
      if (components != expected) {
        err("the vector " + excerpt(value.substr(i, close - i + 1)) + " has " + std::to_string(components) +
            " components; the space has " + std::to_string(expected) + " dimensions");
      }
      const double length = std::sqrt(sum);
      if (!(length > 0.0) || !std::isfinite(length)) err("a space direction has zero or infinite length");
      lengths.push_back(length);
      i = close + 1;
    }
    h.directionLengths = std::move(lengths);
    h.directionsLine = line;
  } else if (field == "space dimension") {
    std::int64_t d = 0;
    if (!parseInteger(value, d) || d < 1 || d > 16) err("not an integer from 1 to 16: " + excerpt(value));
    h.spaceDimension = int(d);
  } else if (field == "space") {
    // The named spaces (format.html "space"): the "-time" ones have a fourth axis.
    h.spaceDimension = lower(std::string(value)).find("time") != std::string::npos ? 4 : 3;
  } else if (field == "data file" || field == "datafile") {
    if (value.empty()) err("no file name given");
    if (value == "LIST" || value.substr(0, 5) == "LIST " ||
        (value.find('%') != std::string_view::npos && words(value).size() >= 4)) {
      err("data split over several files is not supported");
    }
    h.dataFile = std::string(value);
    h.dataFileLine = line;
  } else if (field == "byte skip" || field == "byteskip") {
    std::int64_t n = 0;
    if (!parseInteger(value, n) || n < -1 || n > (std::int64_t(1) << 50))
      err("must be -1 or a non-negative integer, got " + excerpt(value));
    h.byteSkip = n;
  } else if (field == "line skip" || field == "lineskip") {
    std::int64_t n = 0;
    if (!parseInteger(value, n) || n < 0 || n > (std::int64_t(1) << 50))
      err("must be a non-negative integer, got " + excerpt(value));
    h.lineSkip = n;
  }
  // Every other field (content, kinds, centers, space, space origin, units, min, max, ...) does
  // not change the voxels and is ignored.
}

// Reads the header lines from `text`, which starts at the magic. `complete` says whether text
// is the whole file (else it is the first kMaxHeaderBytes).
void parseHeader(Header& h, std::string_view text, bool complete) {
  if (text.empty()) fail(h.path, "not a NRRD file: the file is empty");
  std::size_t pos = 0;
  int line = 0;
  while (true) {
    if (pos >= text.size()) {
      if (!complete) {
        fail(h.path, "no empty line ends the header within its first " + std::to_string(kMaxHeaderBytes) + " bytes");
      }
      h.dataStart = text.size();
      return;  // end of file: only a detached header may end here (checked by the caller)
    }
    const std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos && !complete) {
      fail(h.path, "no empty line ends the header within its first " + std::to_string(kMaxHeaderBytes) + " bytes");
    }
    const std::size_t end = eol == std::string_view::npos ? text.size() : eol;
    std::string_view raw = text.substr(pos, end - pos);
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    pos = eol == std::string_view::npos ? text.size() : eol + 1;
    ++line;

    if (line == 1) {
      const bool magic = raw.size() == 8 && raw.substr(0, 4) == "NRRD" &&
                         std::all_of(raw.begin() + 4, raw.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!magic)
        lineError(h, 1, "not a NRRD file: the first line must be the magic NRRD0001..NRRD0005, got " + excerpt(raw));
      continue;
    }
    if (raw.empty()) {  // the empty line ends the header; attached data follows it
      h.dataStart = pos;
      h.headerEnded = true;
      return;
    }
    for (char c : raw) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 && c != '\t')
        lineError(h, line, "binary data inside the header (a missing empty line before the data?)");
    }
    if (raw.front() == '#') continue;  // comment
    const std::size_t field = raw.find(": ");
    const std::size_t keyValue = raw.find(":=");
    if (keyValue != std::string_view::npos && (field == std::string_view::npos || keyValue < field)) continue;
    if (field == std::string_view::npos || field == 0) {
      lineError(h, line,
                "neither a field ('name: value'), a key/value pair ('key:=value') nor a comment: " + excerpt(raw));
    }
    const std::string name = lower(normaliseSpaces(raw.substr(0, field)));
    parseField(h, line, name, trim(raw.substr(field + 2)));
  }
}

// The detached data file, relative to the header's folder. Unless allowed, it must resolve
// (symbolic links included) to a file inside that folder, and never to the header itself.
std::string detachedDataPath(const Header& h, const std::string& headerPath, bool allowOutside) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(headerPath).parent_path();
  fs::path data(*h.dataFile);
  if (data.is_relative()) data = (folder.empty() ? fs::path(".") : folder) / data;
  data = data.lexically_normal();
  std::error_code ec;
  const fs::path realData = fs::weakly_canonical(data, ec);
  const fs::path realHeader = fs::weakly_canonical(headerPath, ec);
  const auto where = h.path + ":" + std::to_string(h.dataFileLine);
  if (realData == realHeader) fail(where, "field 'data file': " + excerpt(*h.dataFile) + " is the header itself");
  if (!allowOutside) {
    const fs::path realFolder = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
    const fs::path rel = realData.lexically_relative(realFolder);
    if (rel.empty() || *rel.begin() == "..") {
      fail(where, "field 'data file': " + excerpt(*h.dataFile, 80) +
                      " leaves the header's folder; a detached header may only name data beside or below it "
                      "(--allow-data-outside permits it)");
    }
  }
  return data.string();
}

}  // namespace

DataLayout nrrdLayout(const std::string& path, bool allowDataOutsideHeaderFolder) {
  Header h;
  h.path = path;

  // 1. The header text: the whole file when small, else its first kMaxHeaderBytes.
  InputFile file(path, path);
  const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), kMaxHeaderBytes));
  std::string text(want, '\0');
  if (file.read(text.data(), want) != want) fail(path, "cannot read the header");
  parseHeader(h, text, want == file.size());

  // 2. The fields every NRRD needs, and their agreement.
  if (!h.dimension) fail(path, "the header has no 'dimension' field");
  if (!h.type) fail(path, "the header has no 'type' field");
  if (!h.encoding) fail(path, "the header has no 'encoding' field");
  if (!h.sizes) fail(path, "the header has no 'sizes' field");
  const auto dimension = static_cast<std::size_t>(*h.dimension);
  if (h.sizes->size() != dimension) {
    lineError(
        h, h.sizesLine,
        "field 'sizes': " + std::to_string(h.sizes->size()) + " sizes for dimension " + std::to_string(dimension));
  }
  if (h.spacings && h.spacings->size() != dimension) {
    lineError(h, h.spacingsLine,
              "field 'spacings': " + std::to_string(h.spacings->size()) + " values for dimension " +
                  std::to_string(dimension));
  }
  if (h.directionLengths && h.directionLengths->size() != dimension) {
    lineError(h, h.directionsLine,
              "field 'space directions': " + std::to_string(h.directionLengths->size()) + " entries for dimension " +
                  std::to_string(dimension));
  }

  DataLayout layout;
  layout.type = *h.type;
  // Multi-byte data needs "endian"; a file without it was almost surely written little-endian.
  layout.bigEndian = h.bigEndian.value_or(false);
  for (int i = 0; i < 3; ++i) {
    layout.dims[i] = static_cast<int>((*h.sizes)[std::size_t(i)]);
    // "space directions" wins over "spacings" (a file should have only one); "none"/NaN → 1.
    double s = std::nan("");
    if (h.directionLengths) s = (*h.directionLengths)[std::size_t(i)];
    if (std::isnan(s) && h.spacings) s = (*h.spacings)[std::size_t(i)];
    if (std::isnan(s)) s = 1.0;
    if (!(float(s) > 0.0f) || !std::isfinite(float(s))) {
      fail(path, "spacing " + number(s) + " along axis " + std::to_string(i) + " is out of float range");
    }
    layout.spacing[i] = float(s);
  }
  layout.gzip = *h.encoding == "gzip";
  layout.lineSkip = static_cast<std::uint64_t>(h.lineSkip);
  if (h.byteSkip == -1) {
    // -1: the voxels are the last bytes of the file, which only means something uncompressed.
    if (layout.gzip) fail(path, "'byte skip: -1' is only allowed with the raw encoding");
    layout.dataAtEnd = true;
  } else {
    layout.byteSkip = static_cast<std::uint64_t>(h.byteSkip);
  }

  // 3. Where the data is: after the header, or in the data file (relative to the header).
  if (h.dataFile) {
    layout.dataPath = detachedDataPath(h, path, allowDataOutsideHeaderFolder);
    layout.dataName = layout.dataPath + " (data file of " + path + ")";
    layout.fileOffset = 0;
  } else {
    if (!h.headerEnded) {
      fail(path, "the header has no 'data file' field and no empty line after it, so there is no data");
    }
    layout.dataPath = path;
    layout.dataName = path;
    layout.fileOffset = h.dataStart;
  }
  return layout;
}

}  // namespace vvrt::io
