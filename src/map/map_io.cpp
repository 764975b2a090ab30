// Map loading in the ROS map_server / Nav2 convention.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "p3dx/image/png.hpp"
#include "p3dx/io/files.hpp"
#include "p3dx/io/yaml_document.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::map {
namespace {

namespace fs = std::filesystem;

enum class Mode { kTrinary, kScale, kRaw };

struct MapMeta {
  std::string image;
  double resolution = 0.05;
  geometry::Pose2 origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  Mode mode = Mode::kTrinary;
};

// Grey levels 0..255 (and an alpha channel when the image has one), row 0 at the top.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> grey;
  std::vector<std::uint8_t> alpha;  // empty: opaque
  // An 8-bit P5 PGM is not copied: its pixels are read where the file's bytes are, through a
  // table of their grey levels (grey is then empty).
  std::string file_bytes;
  std::size_t raw_offset = 0;
  std::uint8_t raw_grey[256] = {};
  bool raw = false;
};

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw MapError(file + ": " + what);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void checkSize(const std::string& file, long long w, long long h, const LoadOptions& opt) {
  if (w <= 0 || h <= 0) {
    fail(file, "image size " + std::to_string(w) + " x " + std::to_string(h) + " px is empty");
  }
  if (w > opt.max_side_px || h > opt.max_side_px) {
    fail(file, "image size " + std::to_string(w) + " x " + std::to_string(h) +
                   " px exceeds the limit of " + std::to_string(opt.max_side_px) + " px a side");
  }
}

// The file's bytes read one at a time, as std::istream::get would, without copying them into a
// stream (a map image is tens of megabytes).
class ByteCursor {
 public:
  explicit ByteCursor(const std::string& bytes) : bytes_(bytes) {}
  int get() { return pos_ < bytes_.size() ? static_cast<unsigned char>(bytes_[pos_++]) : EOF; }
  void unget() { --pos_; }
  std::size_t tellg() const { return pos_; }

 private:
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

// Reads the next header token of a PNM file, skipping whitespace and '#' comments.
bool pnmToken(ByteCursor& in, std::string& tok) {
  tok.clear();
  int c = in.get();
  while (c != EOF) {
    if (c == '#') {
      while (c != EOF && c != '\n') c = in.get();
    } else if (std::isspace(c)) {
      c = in.get();
    } else {
      break;
    }
  }
  while (c != EOF && !std::isspace(c) && c != '#') {
    tok.push_back(static_cast<char>(c));
    c = in.get();
  }
  if (c == '#') in.unget();
  return !tok.empty();
}

long long pnmNumber(ByteCursor& in, const std::string& file, const char* what) {
  std::string tok;
  if (!pnmToken(in, tok)) fail(file, std::string("truncated PGM header (no ") + what + ")");
  long long v = 0;
  for (char c : tok) {
    if (!std::isdigit(static_cast<unsigned char>(c)) || v > 1000000000LL) {
      fail(file, std::string("bad PGM ") + what + " '" + tok + "'");
    }
    v = v * 10 + (c - '0');
  }
  return v;
}

// The file's bytes: a regular file (a FIFO or device is refused without blocking), at most
// max_bytes.
std::string readBytes(const std::string& file, std::size_t max_bytes, const char* what) {
  try {
    return io::readFile(file, max_bytes);
  } catch (const io::FileError& e) {
    throw MapError(std::string(what) + " " + e.what());
  }
}

GreyImage readPgm(const std::string& file, std::string&& bytes, const LoadOptions& opt) {
  ByteCursor in(bytes);
  std::string magic;
  if (!pnmToken(in, magic) || (magic != "P5" && magic != "P2")) {
    fail(file, "not a PGM image (expected P5 or P2)");
  }
  const long long w = pnmNumber(in, file, "width");
  const long long h = pnmNumber(in, file, "height");
  const long long maxval = pnmNumber(in, file, "maxval");
  checkSize(file, w, h, opt);
  if (maxval < 1 || maxval > 65535)
    fail(file, "PGM maxval " + std::to_string(maxval) + " is invalid");
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const std::size_t bpp = maxval < 256 ? 1 : 2;
  // The declared size must fit in the file before anything is allocated for it: P5 holds
  // n * bpp pixel bytes, P2 at least one digit and one separator per pixel.
  const std::size_t at = in.tellg();
  const std::size_t left = bytes.size() - at;
  const std::size_t need = magic == "P5" ? n * bpp : 2 * n - 1;
  if (need > left) {
    fail(file, "truncated PGM: " + std::to_string(w) + " x " + std::to_string(h) + " px need " +
                   std::to_string(need) + " pixel bytes, the file has " + std::to_string(left));
  }
  GreyImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  auto scale = [maxval](long long v) {
    return static_cast<std::uint8_t>(std::lround(255.0 * static_cast<double>(v) / maxval));
  };
  if (magic == "P5" && bpp == 1) {
    // The header ends with exactly one whitespace byte, already consumed by pnmToken. One table
    // lookup a pixel (the grey level of each raw value), after one pass for the largest value.
    const auto* raw = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
    if (maxval < 255) {
      unsigned char top = 0;
      for (std::size_t i = 0; i < n; ++i) top = std::max(top, raw[i]);
      if (top > maxval) fail(file, "PGM pixel value " + std::to_string(top) + " exceeds maxval");
    }
    for (int v = 0; v < 256; ++v) img.raw_grey[v] = scale(std::min<long long>(v, maxval));
    img.raw = true;
    img.raw_offset = at;
    img.file_bytes = std::move(bytes);
  } else if (magic == "P5") {
    img.grey.resize(n);
    const auto* raw = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
    for (std::size_t i = 0; i < n; ++i) {
      const long long v = (static_cast<long long>(raw[2 * i]) << 8) | raw[2 * i + 1];
      if (v > maxval) fail(file, "PGM pixel value " + std::to_string(v) + " exceeds maxval");
      img.grey[i] = scale(v);
    }
  } else {
    img.grey.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::string tok;
      if (!pnmToken(in, tok)) {
        fail(file, "truncated PGM: " + std::to_string(i) + " of " + std::to_string(n) + " pixels");
      }
      char* end = nullptr;
      const long long v = std::strtoll(tok.c_str(), &end, 10);
      if (*end != '\0' || v < 0 || v > maxval) fail(file, "bad PGM pixel value '" + tok + "'");
      img.grey[i] = scale(v);
    }
  }
  return img;
}

GreyImage readImage(const std::string& file, const LoadOptions& opt) {
  if (!io::nonRegularKind(file).empty() || !fs::exists(file)) {
    const std::string kind = io::nonRegularKind(file);
    fail(file, kind.empty() ? "no such image file" : "is " + kind + ", not an image file");
  }
  std::string bytes = readBytes(file, opt.max_file_bytes, "image");
  const std::string ext = lower(fs::path(file).extension().string());
  if (ext == ".pgm") return readPgm(file, std::move(bytes), opt);
  const auto* u = reinterpret_cast<const std::uint8_t*>(bytes.data());
  long long w = 0;
  long long h = 0;
  if (!image::pngSize(u, bytes.size(), w, h)) {
    fail(file, "not a readable image (PGM or PNG expected)");
  }
  // Check the size before decoding so an absurd image is refused without allocating it: the
  // side limit, and the deflate bound (at most 1032 bytes out per byte in, RFC 1951) on the
  // smallest raw PNG of that size (1 bit a pixel, one filter byte a row).
  checkSize(file, w, h, opt);
  const long long smallest = h * ((w + 7) / 8 + 1);
  if (smallest > 1032LL * static_cast<long long>(bytes.size())) {
    fail(file, "PNG of " + std::to_string(w) + " x " + std::to_string(h) +
                   " px cannot be held in " + std::to_string(bytes.size()) + " bytes");
  }
  image::Image m;
  try {
    m = image::decodePng(u, bytes.size());
  } catch (const image::PngError&) {
    fail(file, "not a readable image (PGM or PNG expected)");
  }
  GreyImage img;
  img.width = m.width;
  img.height = m.height;
  const int ch = m.channels;
  const std::size_t n = static_cast<std::size_t>(m.width) * m.height;
  img.grey.resize(n);
  if (ch == 4 || ch == 2) img.alpha.resize(n);
  const int colour = ch >= 3 ? 3 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = m.pixels.data() + i * ch;
    int sum = 0;
    for (int k = 0; k < colour; ++k) sum += p[k];
    // Nav2 averages the colour channels.
    img.grey[i] = static_cast<std::uint8_t>((sum + colour / 2) / colour);
    if (!img.alpha.empty()) img.alpha[i] = p[ch - 1];
  }
  return img;
}

template <typename T>
T yamlValue(const YAML::Node& root, const std::string& key, const std::string& file,
            const char* type_name) {
  const YAML::Node n = root[key];
  if (!n) fail(file, "missing key '" + key + "'");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(file,
         "key '" + key + "' (line " + std::to_string(n.Mark().line + 1) + ") must be " + type_name);
  }
}

MapMeta readYaml(const std::string& file) {
  const std::string text = readBytes(file, io::kMaxTextFileBytes, "map YAML");
  YAML::Node root;
  try {
    root = io::loadOneYamlDocument(text);
  } catch (const io::YamlDocumentError& e) {
    fail(file, e.what());
  }
  if (!root.IsMap()) fail(file, "the map YAML is not a mapping of keys");
  {
    // yaml-cpp keeps the first of two equal keys silently; a user means one of them.
    std::vector<std::string> seen;
    for (const auto& kv : root) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        fail(file,
             "duplicate key '" + key + "' (line " + std::to_string(kv.first.Mark().line + 1) + ")");
      }
      seen.push_back(key);
    }
  }
  MapMeta m;
  m.image = yamlValue<std::string>(root, "image", file, "a file name");
  m.resolution = yamlValue<double>(root, "resolution", file, "a number");
  if (!(m.resolution > 0.0) || !std::isfinite(m.resolution)) {
    fail(file, "resolution " + std::to_string(m.resolution) + " must be positive");
  }
  const auto origin = yamlValue<std::vector<double>>(root, "origin", file, "a list [x, y, yaw]");
  if (origin.size() != 3) fail(file, "origin must have 3 values [x, y, yaw]");
  for (double v : origin) {
    if (!std::isfinite(v)) fail(file, "origin must be finite");
  }
  m.origin = {origin[0], origin[1], origin[2]};
  const YAML::Node neg = root["negate"];
  if (!neg) fail(file, "missing key 'negate'");
  try {
    m.negate = neg.as<int>() != 0;
  } catch (const YAML::Exception&) {
    try {
      m.negate = neg.as<bool>();
    } catch (const YAML::Exception&) {
      fail(file, "key 'negate' must be 0 or 1");
    }
  }
  m.occupied_thresh = yamlValue<double>(root, "occupied_thresh", file, "a number");
  m.free_thresh = yamlValue<double>(root, "free_thresh", file, "a number");
  if (!(m.free_thresh >= 0.0 && m.occupied_thresh <= 1.0 && m.free_thresh <= m.occupied_thresh)) {
    fail(file, "thresholds must satisfy 0 <= free_thresh (" + std::to_string(m.free_thresh) +
                   ") <= occupied_thresh (" + std::to_string(m.occupied_thresh) + ") <= 1");
  }
  if (root["mode"]) {
    const std::string mode = lower(yamlValue<std::string>(root, "mode", file, "a string"));
    if (mode == "trinary") {
      m.mode = Mode::kTrinary;
    } else if (mode == "scale") {
      m.mode = Mode::kScale;
    } else if (mode == "raw") {
      m.mode = Mode::kRaw;
    } else {
      fail(file, "mode '" + mode + "' is not trinary, scale or raw");
    }
  }
  return m;
}

CellState classify(const MapMeta& m, std::uint8_t v, std::uint8_t alpha) {
  if (m.mode == Mode::kRaw) {
    // Raw: the pixel value is the occupancy in percent; above 100 is unknown.
    if (v > 100) return CellState::kUnknown;
    const double p = v / 100.0;
    if (p > m.occupied_thresh) return CellState::kOccupied;
    if (p < m.free_thresh) return CellState::kFree;
    return CellState::kUnknown;
  }
  if (alpha == 0) return CellState::kUnknown;  // Nav2: transparent pixels are unknown
  const double shade = v / 255.0;
  const double p = m.negate ? shade : 1.0 - shade;
  if (p > m.occupied_thresh) return CellState::kOccupied;
  if (p < m.free_thresh) return CellState::kFree;
  // Scale mode gives intermediate costs in Nav2; a tri-state grid keeps them unknown, i.e.
  // not navigable, which is the safe reading.
  return CellState::kUnknown;
}

// out[i] = cell_of[raw[i]] for i < n. The usual table (thresholds on a grey level) is at most
// three runs of equal cells: then two comparisons a byte, which the compiler vectorizes,
// instead of a look-up.
void classifyBytes(const std::uint8_t* __restrict raw, std::size_t n, const CellState* cell_of,
                   CellState* __restrict out) {
  int runs = 1;
  int bound[2] = {256, 256};  // first value of the second and third runs
  for (int v = 1; v < 256; ++v) {
    if (cell_of[v] == cell_of[v - 1]) continue;
    if (runs == 3) {
      runs = 4;
      break;
    }
    bound[runs - 1] = v;
    ++runs;
  }
  if (runs > 3) {
    for (std::size_t i = 0; i < n; ++i) out[i] = cell_of[raw[i]];
    return;
  }
  const auto c0 = static_cast<std::uint8_t>(cell_of[0]);
  const auto c1 = static_cast<std::uint8_t>(cell_of[std::min(bound[0], 255)]);
  const auto c2 = static_cast<std::uint8_t>(cell_of[255]);
  // v < bound as v <= bound - 1, in bytes (16 a vector).
  const auto last0 = static_cast<std::uint8_t>(bound[0] - 1);
  const auto last1 = static_cast<std::uint8_t>(bound[1] - 1);
  auto* o = reinterpret_cast<std::uint8_t*>(out);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t v = raw[i];
    o[i] = v <= last0 ? c0 : (v <= last1 ? c1 : c2);
  }
}

// The occupancy grid of an image read with its YAML's (or the default) metadata.
OccupancyGrid gridFrom(const MapMeta& meta, const GreyImage& img) {
  OccupancyGrid grid(img.width, img.height, meta.resolution, meta.origin, CellState::kUnknown);
  // The cell of every grey level (opaque), looked up per pixel.
  CellState opaque[256];
  for (int v = 0; v < 256; ++v) opaque[v] = classify(meta, static_cast<std::uint8_t>(v), 255);
  const CellState transparent = classify(meta, 0, 0);
  if (img.raw) {
    // One lookup a pixel from the file's bytes: raw value -> cell.
    CellState cell_of[256];
    for (int v = 0; v < 256; ++v) cell_of[v] = opaque[img.raw_grey[v]];
    const auto* raw = reinterpret_cast<const std::uint8_t*>(img.file_bytes.data()) + img.raw_offset;
    classifyBytes(raw, static_cast<std::size_t>(img.width) * img.height, cell_of, grid.cellData());
    return grid;
  }
  const std::uint8_t* grey = img.grey.data();
  for (int r = 0; r < img.height; ++r) {
    const std::size_t row = static_cast<std::size_t>(r) * img.width;
    if (img.alpha.empty()) {
      for (int c = 0; c < img.width; ++c) grid.set(c, r, opaque[grey[row + c]]);
    } else {
      for (int c = 0; c < img.width; ++c) {
        // Raw mode ignores alpha (classify); the others read a transparent pixel as unknown.
        const bool clear = img.alpha[row + c] == 0 && meta.mode != Mode::kRaw;
        grid.set(c, r, clear ? transparent : opaque[grey[row + c]]);
      }
    }
  }
  return grid;
}

}  // namespace

OccupancyGrid loadMap(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  const std::string kind = io::nonRegularKind(path);
  if (!kind.empty()) fail(path, "is " + kind + ", not a map file");
  const fs::path p(path);
  const std::string ext = lower(p.extension().string());
  MapMeta meta;
  std::string image_path;
  if (ext == ".yaml" || ext == ".yml") {
    meta = readYaml(path);
    const fs::path img(meta.image);
    image_path = img.is_absolute() ? img.string() : (p.parent_path() / img).string();
    // The YAML's image key is what is wrong: name it, not only the path it gave.
    try {
      return gridFrom(meta, readImage(image_path, options));
    } catch (const MapError& e) {
      throw MapError(path + ": image '" + meta.image + "': " + e.what());
    }
  } else {
    fs::path yaml = p;
    yaml.replace_extension(".yaml");
    if (fs::exists(yaml, ec)) {
      meta = readYaml(yaml.string());
      image_path = path;  // the image given wins over the YAML's image key
    } else {
      meta.resolution = options.default_resolution;
      if (!(meta.resolution > 0.0)) fail(path, "resolution must be positive");
      image_path = path;
    }
  }
  return gridFrom(meta, readImage(image_path, options));
}

void saveMap(const OccupancyGrid& grid, const std::string& yaml_path) {
  fs::path yaml(yaml_path);
  fs::path pgm = yaml;
  pgm.replace_extension(".pgm");
  std::string image =
      "P5\n" + std::to_string(grid.width()) + " " + std::to_string(grid.height()) + "\n255\n";
  image.reserve(image.size() + grid.cells().size());
  for (const CellState s : grid.cells()) {
    image.push_back(static_cast<char>(s == CellState::kFree       ? 254
                                      : s == CellState::kOccupied ? 0
                                                                  : 205));
  }
  std::ostringstream out;
  out.precision(10);
  out << "image: " << pgm.filename().string() << "\nresolution: " << grid.resolution()
      << "\norigin: [" << grid.origin().x << ", " << grid.origin().y << ", " << grid.origin().theta
      << "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  try {
    io::writeFileAtomic(pgm.string(), image);
    io::writeFileAtomic(yaml.string(), out.str());
  } catch (const io::FileError& e) {
    throw MapError(e.what());
  }
}

}  // namespace p3dx::map
