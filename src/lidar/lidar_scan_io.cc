#include "lidar/lidar_scan_io.h"

#include <pcl/io/lzf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "common/errors.h"

namespace pdlvo {
namespace {

// Bounds that keep hostile headers from overflowing sizes (a sweep of a
// 128-beam LiDAR has a few million points).
constexpr long long kMaxPoints = 1LL << 30;
constexpr int kMaxFieldCount = 1 << 10;
constexpr std::size_t kMaxFields = 1 << 10;
constexpr std::uint32_t kMaxLzfExpansion = 100;

// What a PCD header says (the lines up to and including DATA).
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long long width = -1, height = 1, points = -1;
  std::string data;
  std::size_t data_offset = 0;  // bytes from the start of the file
};

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

PcdHeader ReadHeader(std::istringstream& in, const std::string& path) {
  PcdHeader h;
  std::string line;
  while (std::getline(in, line)) {
    const std::vector<std::string> t = Tokens(line);
    if (t.empty() || t[0][0] == '#') continue;
    const std::string& key = t[0];
    try {
      if (key == "FIELDS") {
        h.fields.assign(t.begin() + 1, t.end());
      } else if (key == "SIZE") {
        for (std::size_t i = 1; i < t.size(); ++i) h.sizes.push_back(std::stoi(t[i]));
      } else if (key == "TYPE") {
        for (std::size_t i = 1; i < t.size(); ++i) h.types.push_back(t[i][0]);
      } else if (key == "COUNT") {
        for (std::size_t i = 1; i < t.size(); ++i) h.counts.push_back(std::stoi(t[i]));
      } else if (key == "WIDTH" && t.size() == 2) {
        h.width = std::stoll(t[1]);
      } else if (key == "HEIGHT" && t.size() == 2) {
        h.height = std::stoll(t[1]);
      } else if (key == "POINTS" && t.size() == 2) {
        h.points = std::stoll(t[1]);
      } else if (key == "DATA" && t.size() == 2) {
        h.data = t[1];
        const std::streamoff offset = in.tellg();
        if (offset < 0) {
          // DATA was the last line, without a newline: no data follows.
          in.clear();
          h.data_offset = in.str().size();
        } else {
          h.data_offset = static_cast<std::size_t>(offset);
        }
        break;
      } else if (key != "VERSION" && key != "VIEWPOINT") {
        throw FileError(path, "unexpected PCD header line '" + line + "'");
      }
    } catch (const std::logic_error&) {
      throw FileError(path, "malformed PCD header line '" + line + "'");
    }
  }
  if (h.data.empty()) throw FileError(path, "not a PCD file (no DATA line)");
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.fields.empty() || h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
      h.counts.size() != h.fields.size())
    throw FileError(path, "PCD header: FIELDS, SIZE, TYPE and COUNT disagree");
  if (h.fields.size() > kMaxFields) throw FileError(path, "PCD header: too many fields");
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    const int size = h.sizes[f];
    if (size != 1 && size != 2 && size != 4 && size != 8)
      throw FileError(path, "PCD header: SIZE of field '" + h.fields[f] + "' must be 1, 2, 4 or 8");
    if (h.counts[f] < 1 || h.counts[f] > kMaxFieldCount)
      throw FileError(path, "PCD header: bad COUNT of field '" + h.fields[f] + "'");
    if (h.types[f] != 'F' && h.types[f] != 'I' && h.types[f] != 'U')
      throw FileError(path, "PCD header: TYPE of field '" + h.fields[f] + "' must be F, I or U");
  }
  if (h.width < 0 || h.height < 0 || h.width > kMaxPoints || h.height > kMaxPoints)
    throw FileError(path, "PCD header: bad WIDTH or HEIGHT");
  if (h.width * h.height > kMaxPoints) throw FileError(path, "PCD header: too many points");
  if (h.points < 0) h.points = h.width * h.height;
  if (h.points != h.width * h.height) throw FileError(path, "PCD header: POINTS is not WIDTH x HEIGHT");
  return h;
}

// Offset in bytes of a float32 field with one element; -1 if absent.
int FieldOffset(const PcdHeader& h, const std::string& name, const std::string& path) {
  int offset = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    if (h.fields[f] == name) {
      if (h.types[f] != 'F' || h.sizes[f] != 4 || h.counts[f] != 1)
        throw FileError(path, "field '" + name + "' must be a single float32");
      return offset;
    }
    offset += h.sizes[f] * h.counts[f];
  }
  return -1;
}

// Appends one point to the scan, dropping non-finite points of organised
// (non-dense) clouds, where they mark missing returns.
void AddPoint(const float* v, bool with_time, std::size_t i, const std::string& path, LidarScan* scan) {
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) return;
  if (!std::isfinite(v[3]) || (with_time && !std::isfinite(v[4])))
    throw FileError(path, "non-finite intensity or time at point " + std::to_string(i));
  pcl::PointXYZI p;
  p.x = v[0];
  p.y = v[1];
  p.z = v[2];
  p.intensity = v[3];
  scan->points.push_back(p);
  if (with_time) scan->time.push_back(v[4]);
}

// The data of a binary_compressed PCD: after DATA, uint32 compressed size,
// uint32 uncompressed size, then LZF data that holds the fields one after
// another (each field for every point), as PCL writes it.
std::vector<char> DecompressPcdFields(const std::string& bytes, const PcdHeader& h, const std::string& path) {
  std::size_t step = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f) step += static_cast<std::size_t>(h.sizes[f]) * h.counts[f];
  if (h.points > 0 && step > std::numeric_limits<std::uint32_t>::max() / static_cast<std::size_t>(h.points))
    throw FileError(path, "compressed PCD data does not match its header");
  const std::size_t expected = static_cast<std::size_t>(h.points) * step;
  const std::size_t available = bytes.size() >= h.data_offset ? bytes.size() - h.data_offset : 0;
  std::uint32_t sizes[2];
  if (available < sizeof sizes) throw FileError(path, "truncated PCD: no compressed data sizes");
  std::memcpy(sizes, bytes.data() + h.data_offset, sizeof sizes);
  const std::uint32_t compressed = sizes[0], uncompressed = sizes[1];
  if (compressed > available - sizeof sizes) throw FileError(path, "truncated PCD: compressed data cut short");
  if (uncompressed != expected) throw FileError(path, "compressed PCD data does not match its header");
  // LZF expands at most about 100 times: a larger claim is not an LZF stream.
  if (uncompressed / kMaxLzfExpansion > compressed) throw FileError(path, "cannot decompress PCD data");
  std::vector<char> fields(expected);
  if (expected == 0) return fields;
  const unsigned int decoded =
      pcl::lzfDecompress(bytes.data() + h.data_offset + sizeof sizes, compressed, fields.data(), uncompressed);
  if (decoded != uncompressed) throw FileError(path, "cannot decompress PCD data");
  return fields;
}

}  // namespace

LidarScan ReadPcdScan(const std::string& path, PcdIntensity intensity) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw FileError(path, std::filesystem::exists(path) ? "cannot open scan file" : "scan file does not exist");
  }
  std::ostringstream bytes;
  bytes << file.rdbuf();
  if (file.bad()) throw FileError(path, "cannot read scan file");
  return ParsePcdScan(bytes.str(), path, intensity);
}

LidarScan ParsePcdScan(const std::string& bytes, const std::string& path, PcdIntensity intensity) {
  std::istringstream in(bytes);
  const PcdHeader h = ReadHeader(in, path);
  int offsets[5];
  const char* names[5] = {"x", "y", "z", "intensity", "t"};
  for (int f = 0; f < 5; ++f) offsets[f] = FieldOffset(h, names[f], path);
  const bool required = intensity == PcdIntensity::kRequired;
  if (offsets[0] < 0 || offsets[1] < 0 || offsets[2] < 0 || (required && offsets[3] < 0))
    throw FileError(path, required ? "PCD needs fields x y z intensity" : "PCD needs fields x y z");
  // Only intensity may be absent (kOptional): it reads as 0.
  const bool with_time = offsets[4] >= 0;
  const int num = with_time ? 5 : 4;
  const std::size_t n = static_cast<std::size_t>(h.points);

  LidarScan scan;
  if (h.data == "binary") {
    std::size_t step = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) step += static_cast<std::size_t>(h.sizes[f]) * h.counts[f];
    const std::size_t available = bytes.size() >= h.data_offset ? bytes.size() - h.data_offset : 0;
    if (n > available / step) {
      std::ostringstream msg;
      msg << "truncated PCD: " << n << " points of " << step << " bytes need more than the " << available
          << " data bytes the file has";
      throw FileError(path, msg.str());
    }
    scan.points.reserve(n);
    const char* data = bytes.data() + h.data_offset;
    for (std::size_t i = 0; i < n; ++i) {
      float v[5];
      for (int f = 0; f < num; ++f) {
        v[f] = 0.0f;
        if (offsets[f] >= 0) std::memcpy(&v[f], data + i * step + offsets[f], 4);
      }
      AddPoint(v, with_time, i, path, &scan);
    }
  } else if (h.data == "ascii") {
    std::vector<int> column(5, -1);  // column of x, y, z, intensity, t
    for (std::size_t f = 0, col = 0; f < h.fields.size(); col += h.counts[f], ++f) {
      for (int k = 0; k < num; ++k) {
        if (h.fields[f] == names[k]) column[k] = static_cast<int>(col);
      }
    }
    std::string line;
    std::size_t i = 0;
    while (i < n && std::getline(in, line)) {
      const std::vector<std::string> t = Tokens(line);
      if (t.empty()) continue;
      float v[5];
      for (int k = 0; k < num; ++k) {
        v[k] = 0.0f;
        if (column[k] < 0) continue;
        if (column[k] >= static_cast<int>(t.size()))
          throw FileError(path, "PCD point " + std::to_string(i) + " has too few values");
        try {
          v[k] = std::stof(t[column[k]]);
        } catch (const std::logic_error&) {
          // std::stof rejects nothing it can read, so this is garbage.
          throw FileError(path, "PCD point " + std::to_string(i) + ": '" + t[column[k]] + "' is not a number");
        }
      }
      AddPoint(v, with_time, i++, path, &scan);
    }
    if (i < n) throw FileError(path, "truncated PCD: " + std::to_string(i) + " of " + std::to_string(n) + " points");
  } else if (h.data == "binary_compressed") {
    const std::vector<char> fields = DecompressPcdFields(bytes, h, path);
    for (std::size_t i = 0; i < n; ++i) {
      float v[5];
      // The fields one after another, each holding every point's value.
      for (int f = 0; f < num; ++f) {
        v[f] = 0.0f;
        if (offsets[f] >= 0) std::memcpy(&v[f], fields.data() + n * offsets[f] + i * 4, 4);
      }
      AddPoint(v, with_time, i, path, &scan);
    }
  } else {
    throw FileError(path, "unknown PCD DATA type '" + h.data + "'");
  }
  return scan;
}

std::string BinaryPcdHeader(std::size_t points, bool with_time) {
  const std::string n = std::to_string(points);
  return std::string("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n") +
         (with_time ? "FIELDS x y z intensity t\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
                    : "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n") +
         "WIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA binary\n";
}

void WritePcdScan(const LidarScan& scan, const std::string& path) {
  const bool with_time = scan.has_time();
  if (with_time && scan.time.size() != scan.points.size())
    throw FileError(path, "scan has " + std::to_string(scan.time.size()) + " times for " +
                              std::to_string(scan.points.size()) + " points");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw FileError(path, "cannot open for writing");
  const std::size_t n = scan.points.size();
  out << BinaryPcdHeader(n, with_time);
  const int num = with_time ? 5 : 4;
  std::vector<float> data(n * num);
  for (std::size_t i = 0; i < n; ++i) {
    const pcl::PointXYZI& p = scan.points[i];
    float* v = data.data() + i * num;
    v[0] = p.x;
    v[1] = p.y;
    v[2] = p.z;
    v[3] = p.intensity;
    if (with_time) v[4] = scan.time[i];
  }
  out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
  if (!out) throw FileError(path, "write failed");
}

}  // namespace pdlvo
