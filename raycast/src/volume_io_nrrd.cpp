// NRRD headers (http://teem.sourceforge.net/nrrd/format.html): attached (.nrrd, data after the
// first empty line) and detached (.nhdr with "data file:"), encodings raw, gzip and bzip2, 3-D
// scalar volumes of every NRRD scalar type, and 4-D ones whose last axis is not spatial (time,
// a list: read one volume at a time). The fields that shape the voxels are read, and "space",
// "space directions" and "space origin" for the orientation (docs/formats.md); the others
// (content, centers, units, ...) are accepted and ignored, as are key:=value pairs. Errors name
// the file and the header line.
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
  struct Alias {
    const char* name;
    SourceType type;
  };
  static const Alias kAliases[] = {
      {"signed char", SourceType::Int8},
      {"int8", SourceType::Int8},
      {"int8_t", SourceType::Int8},
      {"uchar", SourceType::UInt8},
      {"unsigned char", SourceType::UInt8},
      {"uint8", SourceType::UInt8},
      {"uint8_t", SourceType::UInt8},
      {"short", SourceType::Int16},
      {"short int", SourceType::Int16},
      {"signed short", SourceType::Int16},
      {"signed short int", SourceType::Int16},
      {"int16", SourceType::Int16},
      {"int16_t", SourceType::Int16},
      {"ushort", SourceType::UInt16},
      {"unsigned short", SourceType::UInt16},
      {"unsigned short int", SourceType::UInt16},
      {"uint16", SourceType::UInt16},
      {"uint16_t", SourceType::UInt16},
      {"int", SourceType::Int32},
      {"signed int", SourceType::Int32},
      {"int32", SourceType::Int32},
      {"int32_t", SourceType::Int32},
      {"uint", SourceType::UInt32},
      {"unsigned int", SourceType::UInt32},
      {"uint32", SourceType::UInt32},
      {"uint32_t", SourceType::UInt32},
      {"longlong", SourceType::Int64},
      {"long long", SourceType::Int64},
      {"long long int", SourceType::Int64},
      {"signed long long", SourceType::Int64},
      {"signed long long int", SourceType::Int64},
      {"int64", SourceType::Int64},
      {"int64_t", SourceType::Int64},
      {"ulonglong", SourceType::UInt64},
      {"unsigned long long", SourceType::UInt64},
      {"unsigned long long int", SourceType::UInt64},
      {"uint64", SourceType::UInt64},
      {"uint64_t", SourceType::UInt64},
      {"float", SourceType::Float32},
      {"double", SourceType::Float64},
  };
  for (const Alias& a : kAliases) {
    if (name == a.name) {
      out = a.type;
      return true;
    }
  }
  return false;
}

// A named NRRD space (format.html "space"): its dimension, and for the anatomical ones the signs
// that turn it into RAS.
struct NamedSpace {
  int dimension = 3;
  bool anatomical = false;
  glm::vec3 toRas{1.0f};
  std::string name;  // the long name, as messages and VolumeOrientation::space say it
};

bool parseSpace(const std::string& value, NamedSpace& out) {
  struct Entry {
    const char* name;
    const char* abbreviation;
    int dimension;
    bool anatomical;
    glm::vec3 toRas;
  };
  static const Entry kSpaces[] = {
      {"right-anterior-superior", "ras", 3, true, {1, 1, 1}},
      {"left-anterior-superior", "las", 3, true, {-1, 1, 1}},
      {"left-posterior-superior", "lps", 3, true, {-1, -1, 1}},
      {"right-anterior-superior-time", "rast", 4, true, {1, 1, 1}},
      {"left-anterior-superior-time", "last", 4, true, {-1, 1, 1}},
      {"left-posterior-superior-time", "lpst", 4, true, {-1, -1, 1}},
      {"scanner-xyz", "", 3, false, {1, 1, 1}},
      {"scanner-xyz-time", "", 4, false, {1, 1, 1}},
      {"3d-right-handed", "", 3, false, {1, 1, 1}},
      {"3d-left-handed", "", 3, false, {1, 1, 1}},
      {"3d-right-handed-time", "", 4, false, {1, 1, 1}},
      {"3d-left-handed-time", "", 4, false, {1, 1, 1}},
  };
  const std::string v = lower(value);
  for (const Entry& e : kSpaces) {
    if (v == e.name || (e.abbreviation[0] != '\0' && v == e.abbreviation)) {
      out = NamedSpace{e.dimension, e.anatomical, e.toRas, e.name};
      return true;
    }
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
  std::vector<std::vector<double>> directions;          // the vectors; empty: "none"
  int directionsLine = 0;
  std::optional<int> spaceDimension;  // from "space" or "space dimension" (before "space directions")
  std::optional<NamedSpace> space;
  std::optional<std::vector<double>> spaceOrigin;
  int spaceOriginLine = 0;
  std::optional<std::vector<std::string>> kinds;
  int kindsLine = 0;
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
    if (d != 3 && d != 4)
      err("dimension " + std::to_string(d) + " is not supported (3-D volumes, and 4-D ones read a volume at a time)");
    h.dimension = int(d);
    h.dimensionLine = line;
  } else if (field == "type") {
    SourceType t;
    const std::string name = lower(normaliseSpaces(value));
    if (!parseNrrdType(name, t)) {
      err("type " + excerpt(value) +
          (name == "block" ? " (opaque blocks) holds no scalar values to render"
                           : " is not a NRRD type (the integer types from int8 to uint64, float and double are)"));
    }
    h.type = t;
  } else if (field == "encoding") {
    const std::string e = lower(std::string(value));
    if (e == "raw") h.encoding = "raw";
    else if (e == "gzip" || e == "gz") h.encoding = "gzip";
    else if (e == "bzip2" || e == "bz2") h.encoding = "bzip2";
    else err("encoding " + excerpt(value) + " is not supported (raw, gzip and bzip2 are)");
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
    std::vector<std::vector<double>> vectors;
    std::size_t i = 0;
    while (i < value.size()) {
      while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
      if (i >= value.size()) break;
      if (value.substr(i, 4) == "none") {
        lengths.push_back(std::nan(""));
        vectors.emplace_back();
        i += 4;
        continue;
      }
      if (value[i] != '(') err("expected a vector '(x,y,z)' or 'none' at " + excerpt(value.substr(i)));
      const std::size_t close = value.find(')', i);
      if (close == std::string_view::npos) err("vector without ')' at " + excerpt(value.substr(i)));
      std::string_view inner = value.substr(i + 1, close - i - 1);
      double sum = 0.0;
      int components = 0;
      std::vector<double> vector;
      while (true) {
        const std::size_t comma = inner.find(',');
        const std::string_view part = trim(inner.substr(0, comma));
        double c = 0.0;
        if (!parseReal(part, c) || !std::isfinite(c))
          err("vector component " + excerpt(part) + " is not a finite number");
        sum += c * c;
        vector.push_back(c);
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
      vectors.push_back(std::move(vector));
      i = close + 1;
    }
    h.directionLengths = std::move(lengths);
    h.directions = std::move(vectors);
    h.directionsLine = line;
  } else if (field == "space dimension") {
    std::int64_t d = 0;
    if (!parseInteger(value, d) || d < 1 || d > 16) err("not an integer from 1 to 16: " + excerpt(value));
    h.spaceDimension = int(d);
  } else if (field == "space") {
    // The named spaces (format.html "space"): the "-time" ones have a fourth axis.
    NamedSpace named;
    if (!parseSpace(std::string(value), named)) {
      err("unknown space " + excerpt(value) +
          " (NRRD names right-anterior-superior, left-anterior-superior, left-posterior-superior, scanner-xyz, "
          "3D-right-handed, 3D-left-handed and their -time forms)");
    }
    h.spaceDimension = named.dimension;
    h.space = named;
  } else if (field == "space origin") {
    // "(x,y,z)": where the centre of the first voxel is.
    const std::string_view v = trim(value);
    if (v.size() < 2 || v.front() != '(' || v.back() != ')') err("expected a vector '(x,y,z)', got " + excerpt(value));
    std::vector<double> origin;
    std::string_view inner = v.substr(1, v.size() - 2);
    while (true) {
      const std::size_t comma = inner.find(',');
      const std::string_view part = trim(inner.substr(0, comma));
      double c = 0.0;
      if (!parseReal(part, c) || !std::isfinite(c)) err("component " + excerpt(part) + " is not a finite number");
      origin.push_back(c);
      if (comma == std::string_view::npos) break;
      inner.remove_prefix(comma + 1);
    }
    const int expected = h.spaceDimension.value_or(3);
    if (int(origin.size()) != expected) {
      err("the origin has " + std::to_string(origin.size()) + " components; the space has " + std::to_string(expected) +
          " dimensions");
    }
    h.spaceOrigin = std::move(origin);
    h.spaceOriginLine = line;
  } else if (field == "kinds") {
    std::vector<std::string> kinds;
    for (std::string_view w : words(value)) kinds.emplace_back(w);
    h.kinds = std::move(kinds);
    h.kindsLine = line;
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

  if (h.kinds && h.kinds->size() != dimension) {
    lineError(
        h, h.kindsLine,
        "field 'kinds': " + std::to_string(h.kinds->size()) + " kinds for dimension " + std::to_string(dimension));
  }
  if (dimension == 4) {
    // The three spatial axes must come first (x fastest): a fourth axis last is a series of
    // volumes (time, a list), read one at a time. A non-spatial axis first (a vector or colour
    // per voxel, as for diffusion or RGB data) interleaves the values and is not a scalar volume.
    auto spatialKind = [](const std::string& kind) {
      const std::string k = lower(kind);
      return k == "domain" || k == "space" || k == "???" || k == "none";
    };
    for (std::size_t i = 0; i < 3; ++i) {
      const bool noDirection = !h.directions.empty() && h.directions[i].empty();
      const bool otherKind = h.kinds && !spatialKind((*h.kinds)[i]);
      if (noDirection || otherKind) {
        lineError(h, otherKind ? h.kindsLine : h.directionsLine,
                  "axis " + std::to_string(i) + " of the 4-D data is not spatial" +
                      (otherKind ? " (kind '" + printable((*h.kinds)[i]) + "')" : " (space direction 'none')") +
                      ": vvrt reads scalar volumes, and a 4-D file only with its non-spatial axis last");
      }
    }
    // The series axis has no direction ('none'), or in a "-time" space one along time only
    // ((0,0,0,dt)); a spatial component would make it a fourth spatial axis.
    if (!h.directions.empty() && !h.directions[3].empty()) {
      const std::vector<double>& d = h.directions[3];
      const bool spatial = std::any_of(d.begin(), d.begin() + std::min<std::ptrdiff_t>(3, std::ptrdiff_t(d.size())),
                                       [](double c) { return c != 0.0; });
      if (spatial) {
        lineError(h, h.directionsLine,
                  "field 'space directions': the fourth axis points in space, so the data is not a series of "
                  "3-D volumes (its entry must be 'none', or along time only in a -time space)");
      }
    }
  }

  DataLayout layout;
  layout.type = *h.type;
  layout.exactStream = true;
  if (dimension == 4) layout.frames = static_cast<int>((*h.sizes)[3]);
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
  layout.bzip2 = *h.encoding == "bzip2";
  layout.lineSkip = static_cast<std::uint64_t>(h.lineSkip);
  if (h.byteSkip == -1) {
    // -1: the voxels are the last bytes of the file, which only means something uncompressed.
    if (layout.gzip || layout.bzip2) fail(path, "'byte skip: -1' is only allowed with the raw encoding");
    layout.dataAtEnd = true;
  } else {
    layout.byteSkip = static_cast<std::uint64_t>(h.byteSkip);
  }

  // 3. The orientation: unit axis directions and the origin, in RAS for the anatomical spaces.
  // A space of fewer than three dimensions (a 2-D space in a 3-D array) does not orient a volume.
  if (!h.directions.empty() && h.spaceDimension.value_or(3) >= 3) {
    VolumeOrientation& o = layout.orientation;
    const glm::vec3 flip = h.space ? h.space->toRas : glm::vec3(1.0f);
    o.known = true;
    o.space = h.space ? (h.space->anatomical ? "RAS" : h.space->name) : "unnamed";
    o.source = std::string("nrrd space directions") +
               (h.space ? " (" + h.space->name + ")"
                        : " (space dimension " + std::to_string(h.spaceDimension.value_or(3)) + ")");
    for (int i = 0; i < 3; ++i) {
      const std::vector<double>& d = h.directions[std::size_t(i)];
      const double length = (*h.directionLengths)[std::size_t(i)];
      for (int c = 0; c < 3 && c < int(d.size()); ++c)
        o.axes[i][c] = float(d[std::size_t(c)] / length) * flip[c] + 0.0f;  // + 0: no -0 in reports
    }
    if (h.spaceOrigin) {
      for (int c = 0; c < 3 && c < int(h.spaceOrigin->size()); ++c)
        o.origin[c] = float((*h.spaceOrigin)[std::size_t(c)]) * flip[c] + 0.0f;
    }
  }

  // 4. Where the data is: after the header, or in the data file (relative to the header).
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
