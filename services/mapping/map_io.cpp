#include "services/mapping/map_io.hpp"

#include "common/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace tiago::mapping {
namespace {

namespace fs = std::filesystem;

constexpr std::uint8_t kPixelOccupied = 0;
constexpr std::uint8_t kPixelUnknown = 205;
constexpr std::uint8_t kPixelFree = 254;

// The thresholds written to the YAML are kept strictly between the
// occupancies of the three greys we write (white 1/255, grey 50/255,
// black 1), so that any map_server reads back what was written. 0.196 is
// what ROS 1 map_saver writes.
constexpr double kWrittenFreeMin = 0.01;
constexpr double kWrittenFreeMax = 0.196;
constexpr double kWrittenOccupiedMin = 0.2;
constexpr double kWrittenOccupiedMax = 0.99;

// std::strerror is not thread-safe.
std::string errno_text(int err) { return std::generic_category().message(err); }

[[noreturn]] void throw_io(const fs::path& path, std::string_view what, int err) {
  throw std::runtime_error(fmt::format("{}: {}: {}", path.string(), what, errno_text(err)));
}

// ---------------------------------------------------------------- writing

// fmt's "{}" is the shortest text that reads back as the same double; a
// '.' is added where it has none (1 -> 1.0, 1e-05 -> 1.0e-05) because
// YAML 1.1 readers such as PyYAML take "1e-05" for a string.
std::string yaml_number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find('.') == std::string::npos) s.insert(std::min(s.find_first_of("eE"), s.size()), ".0");
  return s;
}

// Quoted only if the name needs it (a ':' or '#', leading spaces...).
std::string yaml_string(const std::string& s) {
  YAML::Emitter out;
  out << s;
  return out.c_str();
}

std::uint8_t pixel_of(std::int8_t value, int free_percent, int occupied_percent) {
  if (value < 0) return kPixelUnknown;
  if (value >= occupied_percent) return kPixelOccupied;
  if (value <= free_percent) return kPixelFree;
  return kPixelUnknown;
}

std::string pgm_bytes(const grid::OccupancyGrid& map, const MapFileThresholds& t) {
  // Whole percents, as map_saver: 0.29 * 100 is 28.999.. in binary, and a
  // cell of 29 must still be written free.
  const int free_percent = static_cast<int>(std::lround(t.free_thresh * 100.0));
  const int occupied_percent = static_cast<int>(std::lround(t.occupied_thresh * 100.0));
  const int w = map.info.width;
  const int h = map.info.height;
  std::string bytes = fmt::format("P5\n{} {}\n255\n", w, h);
  bytes.reserve(bytes.size() + map.info.size());
  for (int row = 0; row < h; ++row) {
    const int y = h - 1 - row;  // image row 0 is the top of the map
    for (int x = 0; x < w; ++x)
      bytes.push_back(static_cast<char>(pixel_of(map[grid::Cell{x, y}], free_percent, occupied_percent)));
  }
  return bytes;
}

std::string yaml_text(const grid::OccupancyGrid& map, const fs::path& pgm_path, const MapFileThresholds& t) {
  const double occupied = std::clamp(t.occupied_thresh, kWrittenOccupiedMin, kWrittenOccupiedMax);
  const double free = std::clamp(t.free_thresh, kWrittenFreeMin, kWrittenFreeMax);
  return fmt::format(
      "image: {}\n"
      "mode: trinary\n"
      "resolution: {}\n"
      "origin: [{}, {}, 0.0]\n"
      "negate: 0\n"
      "occupied_thresh: {}\n"
      "free_thresh: {}\n",
      yaml_string(pgm_path.filename().string()), yaml_number(map.info.resolution),
      yaml_number(map.info.origin.x()), yaml_number(map.info.origin.y()), yaml_number(occupied),
      yaml_number(free));
}

void check_savable(const grid::OccupancyGrid& map, const fs::path& yaml_path, const fs::path& pgm_path,
                   const MapFileThresholds& t) {
  const auto& info = map.info;
  if (info.width <= 0 || info.height <= 0)
    throw std::invalid_argument(fmt::format("save_map: the grid is empty ({} x {})", info.width, info.height));
  if (map.data.size() != info.size())
    throw std::invalid_argument(
        fmt::format("save_map: the grid has {} values for {} x {} cells", map.data.size(), info.width, info.height));
  if (!(std::isfinite(info.resolution) && info.resolution > 0))
    throw std::invalid_argument(fmt::format("save_map: resolution {} m is not positive", info.resolution));
  if (!(std::isfinite(info.origin.x()) && std::isfinite(info.origin.y())))
    throw std::invalid_argument("save_map: the origin is not finite");
  if (!(0.0 <= t.free_thresh && t.free_thresh < t.occupied_thresh && t.occupied_thresh <= 1.0))
    throw std::invalid_argument(fmt::format("save_map: thresholds must be 0 <= free ({}) < occupied ({}) <= 1",
                                            t.free_thresh, t.occupied_thresh));
  if (pgm_path == yaml_path)
    throw std::invalid_argument(fmt::format("save_map: {}: the YAML path must not end in .pgm", yaml_path.string()));
}

// Makes the renames in `dir` durable, so that the PGM's new name reaches
// the disk before the YAML's.
void fsync_directory(const fs::path& dir) {
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw_io(d, "cannot open the directory to flush it", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // Some file systems cannot fsync a directory; the rename is all they offer.
  if (rc != 0 && err != EINVAL && err != ENOTSUP) throw_io(d, "cannot flush the directory", err);
}

std::atomic<unsigned> temp_counter{0};

void write_atomically(const fs::path& target, std::string_view bytes) {
  const fs::path dir = target.parent_path();
  // Hidden and named after its target, so that one left by a power cut is
  // recognisable; pid and counter keep concurrent writers apart.
  fs::path temp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    temp = dir / fmt::format(".{}.{}.{}.tmp", target.filename().string(), ::getpid(), temp_counter++);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt >= 100)) throw_io(target, "cannot create a temporary file", errno);
  }
  const auto fail = [&](std::string_view what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    throw_io(target, what, err);
  };
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot flush to disk", errno);
  const int closed = ::close(fd);
  fd = -1;  // released even when close fails
  if (closed != 0) fail("cannot close", errno);
  if (::rename(temp.c_str(), target.c_str()) != 0) fail("cannot replace it", errno);
  fsync_directory(dir);
}

// ---------------------------------------------------------------- reading

/// The map_server YAML; every key but mode is required.
struct MapYaml {
  std::string image;
  double resolution{0};          ///< m per cell
  std::vector<double> origin;    ///< x m, y m, yaw rad
  int negate{0};
  double occupied_thresh{0};
  double free_thresh{0};
  std::string mode{"trinary"};

  template <class V> void visit(V& v) {
    v("image", image);
    v("resolution", resolution, config::GreaterThan{0.0});
    v("origin", origin, config::Numbers{3});
    v("negate", negate, config::Range{0, 1});
    v("occupied_thresh", occupied_thresh, config::Range{0, 1});
    v("free_thresh", free_thresh, config::Range{0, 1});
    v("mode", mode, config::OneOf{{"trinary", "scale", "raw"}});
  }
};

MapYaml read_map_yaml(const fs::path& yaml_path) {
  const std::string file = yaml_path.string();
  const YAML::Node node = config::read_yaml_file(yaml_path);
  MapYaml y;
  config::Reader reader(file, node, "");
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    if (!node.IsMap() || !node[key])
      throw config::ConfigError(file, key,
                                "missing (a map_server map needs image, resolution, origin, negate, "
                                "occupied_thresh and free_thresh)");
  // Unknown keys are not rejected: other tools add their own, and map_server ignores them.
  y.visit(reader);
  if (y.image.empty()) throw config::ConfigError(file, "image", "expected the image's file name, got ''");
  if (y.origin[2] != 0.0)
    throw config::ConfigError(
        file, "origin", fmt::format("yaw {} rad is not supported: the map must be aligned with the world (yaw 0)",
                                    y.origin[2]));
  if (!(y.free_thresh < y.occupied_thresh))
    throw config::ConfigError(file, "free_thresh",
                              fmt::format("expected less than occupied_thresh ({}), got {}", y.occupied_thresh,
                                          y.free_thresh));
  return y;
}

std::string read_file(const fs::path& path, const fs::path& yaml_path) {
  const auto fail = [&](std::string_view what, int err) {
    throw std::runtime_error(fmt::format("{}: {}: {} (image of {})", path.string(), what, errno_text(err),
                                         yaml_path.string()));
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot open the map image", errno);
  std::string bytes;
  std::array<char, 1 << 16> chunk{};
  for (;;) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("cannot read the map image", err);
    }
    bytes.append(chunk.data(), static_cast<std::size_t>(n));
  }
  ::close(fd);
  return bytes;
}

struct Pgm {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> pixels;  ///< row-major, row 0 at the top
};

/// Netpbm PGM, binary (P5) or ASCII (P2), maxval 255. `fail` throws.
class PgmParser {
 public:
  PgmParser(const std::string& bytes, const fs::path& path, const fs::path& yaml_path)
      : bytes_(bytes), path_(path), yaml_path_(yaml_path) {}

  Pgm parse() {
    if (bytes_.size() < 2 || bytes_[0] != 'P' || (bytes_[1] != '5' && bytes_[1] != '2'))
      fail("not a PGM image (expected 'P5' or 'P2' at the start)");
    const bool ascii = bytes_[1] == '2';
    pos_ = 2;
    Pgm pgm;
    pgm.width = header_number("width");
    pgm.height = header_number("height");
    const int maxval = header_number("maxval");
    if (pgm.width <= 0 || pgm.height <= 0) fail(fmt::format("the image is empty ({} x {})", pgm.width, pgm.height));
    if (maxval != 255) fail(fmt::format("maxval {} is not supported: expected an 8-bit image (maxval 255)", maxval));
    const auto count = static_cast<std::size_t>(pgm.width) * static_cast<std::size_t>(pgm.height);
    // Grid indices are int; and no file this small can hold that many
    // pixels, which is checked before a huge header makes us allocate.
    if (count > static_cast<std::size_t>(INT_MAX))
      fail(fmt::format("{} x {} pixels is too large", pgm.width, pgm.height));
    const std::size_t after_header = pos_ + 1;
    if (after_header > bytes_.size() || count > bytes_.size() - after_header)
      fail(fmt::format("truncated: {} x {} = {} pixels expected, the file has {} bytes after its header",
                       pgm.width, pgm.height, count, bytes_.size() - std::min(after_header, bytes_.size())));
    if (!is_space(bytes_[pos_])) fail("bad header: expected a space after the maxval");
    pos_ = after_header;  // exactly one whitespace byte before a binary raster
    pgm.pixels.reserve(count);
    if (!ascii) {
      const auto* begin = reinterpret_cast<const std::uint8_t*>(bytes_.data()) + pos_;
      pgm.pixels.assign(begin, begin + count);
      return pgm;
    }
    for (std::size_t i = 0; i < count; ++i) {
      skip_space_and_comments();
      if (pos_ >= bytes_.size())
        fail(fmt::format("truncated: {} x {} = {} pixels expected, found {}", pgm.width, pgm.height, count, i));
      const int v = number("pixel");
      if (v > maxval) fail(fmt::format("pixel {} is {}, above the maxval {}", i, v, maxval));
      pgm.pixels.push_back(static_cast<std::uint8_t>(v));
    }
    return pgm;
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: {} (image of {})", path_.string(), what, yaml_path_.string()));
  }

  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else if (is_space(bytes_[pos_])) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  int header_number(const char* what) {
    const std::size_t before = pos_;
    skip_space_and_comments();
    if (pos_ >= bytes_.size()) fail(fmt::format("truncated: the header ends before the {}", what));
    if (pos_ == before) fail(fmt::format("bad header: expected a space before the {}", what));
    return number(what);
  }

  int number(const char* what) {
    if (!is_digit(bytes_[pos_]))
      fail(fmt::format("bad {}: expected a number, got '{}'", what, bytes_[pos_]));
    long long v = 0;
    while (pos_ < bytes_.size() && is_digit(bytes_[pos_])) {
      v = v * 10 + (bytes_[pos_] - '0');
      if (v > INT_MAX) fail(fmt::format("bad {}: too large", what));
      ++pos_;
    }
    return static_cast<int>(v);
  }

  const std::string& bytes_;
  const fs::path& path_;
  const fs::path& yaml_path_;
  std::size_t pos_{0};
};

/// The cell value of each of the 256 pixel values, as map_server reads them.
std::array<std::int8_t, 256> value_table(const MapYaml& y) {
  std::array<std::int8_t, 256> table{};
  for (int pixel = 0; pixel < 256; ++pixel) {
    const int p = y.negate ? 255 - pixel : pixel;
    std::int8_t& value = table[static_cast<std::size_t>(pixel)];
    if (y.mode == "raw") {
      value = p <= 100 ? static_cast<std::int8_t>(p) : grid::kUnknown;
      continue;
    }
    const double occ = (255 - p) / 255.0;
    if (occ > y.occupied_thresh) {
      value = grid::kOccupied;
    } else if (occ < y.free_thresh) {
      value = grid::kFree;
    } else if (y.mode == "trinary") {
      value = grid::kUnknown;
    } else {
      const double ratio = (occ - y.free_thresh) / (y.occupied_thresh - y.free_thresh);
      value = static_cast<std::int8_t>(std::lround(99.0 * ratio));
    }
  }
  return table;
}

}  // namespace

void save_map(const grid::OccupancyGrid& map, const std::filesystem::path& yaml_path, const MapFileThresholds& t) {
  const fs::path pgm_path = fs::path(yaml_path).replace_extension(".pgm");
  check_savable(map, yaml_path, pgm_path, t);
  // The PGM first: a YAML never names an image that is not complete.
  write_atomically(pgm_path, pgm_bytes(map, t));
  write_atomically(yaml_path, yaml_text(map, pgm_path, t));
}

grid::OccupancyGrid load_map(const std::filesystem::path& yaml_path) {
  const MapYaml y = read_map_yaml(yaml_path);
  fs::path image = y.image;
  if (image.is_relative()) image = yaml_path.parent_path() / image;
  const std::string bytes = read_file(image, yaml_path);
  const Pgm pgm = PgmParser(bytes, image, yaml_path).parse();

  grid::GridInfo info;
  info.resolution = y.resolution;
  info.origin = {y.origin[0], y.origin[1]};
  info.width = pgm.width;
  info.height = pgm.height;
  grid::OccupancyGrid map(info, grid::kUnknown);
  const auto table = value_table(y);
  for (int row = 0; row < pgm.height; ++row) {
    const int gy = pgm.height - 1 - row;  // image row 0 is the top of the map
    for (int x = 0; x < pgm.width; ++x) {
      const auto pixel = pgm.pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(pgm.width) +
                                    static_cast<std::size_t>(x)];
      map[grid::Cell{x, gy}] = table[pixel];
    }
  }
  return map;
}

}  // namespace tiago::mapping
