#include "io/ford_scan_mat.h"

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "common/errors.h"

#ifdef PDLVO_HAVE_MATIO
#include <matio.h>
#endif

namespace fs = std::filesystem;

namespace pdlvo {

#ifndef PDLVO_HAVE_MATIO

bool FordMatSupported() { return false; }

FordMatScan ReadFordMatScan(const std::string& path, bool) {
  throw FileError(path,
                  "this pdlvo was built without libmatio, so it cannot read SCANS/*.mat (install libmatio-dev and "
                  "rebuild, or convert the scans to pcd/%04d.pcd with fields x y z)");
}

void WriteFordMatScan(const FordMatScan&, const std::string& path, bool) {
  throw FileError(path, "this pdlvo was built without libmatio, so it cannot write .mat files");
}

#else

namespace {

// matio reports problems through a log function; the caller turns them into
// one InputError, so the messages themselves are dropped.
void QuietMatioLog(int, char*) {}

void SilenceMatio() {
  static const bool silenced = [] {
    Mat_LogInitFunc("pdlvo", QuietMatioLog);
    return true;
  }();
  (void)silenced;
}

struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};

std::uint32_t Word(const std::vector<unsigned char>& bytes, std::size_t at, bool little_endian) {
  std::uint32_t w = 0;
  for (int i = 0; i < 4; ++i)
    w |= static_cast<std::uint32_t>(bytes[at + i]) << (8 * (little_endian ? i : 3 - i));
  return w;
}

// matio trusts the sizes in a v5 file: a truncated one can leave a struct
// without its fields, and reading them then crashes. So every top-level
// element must be whole before matio sees the file. (v7.3 files are HDF5,
// which checks itself.)
void CheckMat5Complete(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  constexpr std::size_t kHeader = 128;
  if (bytes.size() < kHeader || std::string(bytes.begin(), bytes.begin() + 6) != "MATLAB")
    throw FileError(path, "not a MATLAB .mat file (no 128-byte MATLAB header)");
  if (std::string(bytes.begin(), bytes.begin() + 10) == "MATLAB 7.3") return;
  const bool little_endian = bytes[126] == 'I' && bytes[127] == 'M';
  if (!little_endian && !(bytes[126] == 'M' && bytes[127] == 'I'))
    throw FileError(path, "not a MATLAB v5 .mat file (bad endian indicator)");
  std::size_t at = kHeader;
  while (at < bytes.size()) {
    if (bytes.size() - at < 8) throw FileError(path, "truncated .mat file (a data element tag is cut)");
    const std::uint32_t first = Word(bytes, at, little_endian);
    if ((first >> 16) != 0) {  // small data element: type and size in one word, 4 bytes of data
      at += 8;
      continue;
    }
    const std::uint64_t size = Word(bytes, at + 4, little_endian);
    if (size > bytes.size() - at - 8)
      throw FileError(path, "truncated .mat file: a data element of " + std::to_string(size) + " bytes at byte " +
                                std::to_string(at) + " runs past the end (" + std::to_string(bytes.size()) +
                                " bytes)");
    at += 8 + static_cast<std::size_t>(size);
    constexpr std::uint32_t kCompressed = 15;  // miCOMPRESSED elements are not padded to 8 bytes
    if (first != kCompressed) at = std::min(bytes.size(), (at + 7) / 8 * 8);
  }
}

std::size_t NumElements(const matvar_t* var) {
  std::size_t n = 1;
  for (int d = 0; d < var->rank; ++d) n *= var->dims[d];
  return n;
}

template <typename T>
void AppendAs(const void* data, std::size_t n, std::vector<double>* out) {
  const T* values = static_cast<const T*>(data);
  for (std::size_t i = 0; i < n; ++i) out->push_back(static_cast<double>(values[i]));
}

// A real numeric field of SCAN as doubles (column-major, as MATLAB stores it).
std::vector<double> NumericField(const matvar_t* scan, const char* name, const std::string& path, bool* present) {
  matvar_t* field = Mat_VarGetStructFieldByName(const_cast<matvar_t*>(scan), name, 0);
  *present = field != nullptr;
  if (field == nullptr) return {};
  const std::size_t n = NumElements(field);
  if (field->isComplex || (n > 0 && field->data == nullptr))
    throw FileError(path, std::string("SCAN.") + name + " is not a real numeric array");
  std::vector<double> out;
  out.reserve(n);
  switch (field->class_type) {
    case MAT_C_DOUBLE: AppendAs<double>(field->data, n, &out); break;
    case MAT_C_SINGLE: AppendAs<float>(field->data, n, &out); break;
    case MAT_C_INT8: AppendAs<std::int8_t>(field->data, n, &out); break;
    case MAT_C_UINT8: AppendAs<std::uint8_t>(field->data, n, &out); break;
    case MAT_C_INT16: AppendAs<std::int16_t>(field->data, n, &out); break;
    case MAT_C_UINT16: AppendAs<std::uint16_t>(field->data, n, &out); break;
    case MAT_C_INT32: AppendAs<std::int32_t>(field->data, n, &out); break;
    case MAT_C_UINT32: AppendAs<std::uint32_t>(field->data, n, &out); break;
    case MAT_C_INT64: AppendAs<std::int64_t>(field->data, n, &out); break;
    case MAT_C_UINT64: AppendAs<std::uint64_t>(field->data, n, &out); break;
    default:
      throw FileError(path, std::string("SCAN.") + name + " is not a numeric array");
  }
  return out;
}

std::vector<double> RequiredField(const matvar_t* scan, const char* name, const std::string& path) {
  bool present = false;
  std::vector<double> values = NumericField(scan, name, path, &present);
  if (!present) throw FileError(path, std::string("SCAN has no field ") + name);
  return values;
}

double FiniteScalar(const matvar_t* scan, const char* name, const std::string& path) {
  const std::vector<double> v = RequiredField(scan, name, path);
  if (v.size() != 1 || !std::isfinite(v[0]))
    throw FileError(path, std::string("SCAN.") + name + " must be one finite number");
  return v[0];
}

// A field of the struct being written; matio copies `values`.
matvar_t* DoubleVar(const char* name, std::size_t rows, std::size_t cols, const std::vector<double>& values) {
  std::size_t dims[2] = {rows, cols};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(values.data()), 0);
}

}  // namespace

bool FordMatSupported() { return true; }

FordMatScan ReadFordMatScan(const std::string& path, bool with_points) {
  if (!fs::exists(path)) throw FileError(path, "scan file does not exist");
  CheckMat5Complete(path);
  SilenceMatio();
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw FileError(path, "not a MATLAB .mat file (or unreadable)");
  std::unique_ptr<matvar_t, VarFreer> scan(Mat_VarRead(mat.get(), "SCAN"));
  if (!scan) throw FileError(path, "no variable SCAN (or the file is truncated)");
  if (scan->class_type != MAT_C_STRUCT || NumElements(scan.get()) != 1)
    throw FileError(path, "SCAN is not a 1x1 struct");
  const unsigned num_fields = Mat_VarGetNumberOfFields(scan.get());
  matvar_t* const* fields = static_cast<matvar_t* const*>(scan->data);
  for (unsigned f = 0; f < num_fields; ++f)
    if (fields == nullptr || fields[f] == nullptr) throw FileError(path, "SCAN's fields are missing (a corrupt file)");

  FordMatScan out;
  out.timestamp_laser_us = FiniteScalar(scan.get(), "timestamp_laser", path);
  out.timestamp_camera_us = FiniteScalar(scan.get(), "timestamp_camera", path);
  const double image_index = FiniteScalar(scan.get(), "image_index", path);
  if (std::floor(image_index) != image_index || image_index < 0 || image_index > 1e9)
    throw FileError(path, "SCAN.image_index must be a non-negative integer");
  out.image_index = static_cast<int>(image_index);
  bool has_pose = false;
  const std::vector<double> x_wv = NumericField(scan.get(), "X_wv", path, &has_pose);
  if (has_pose) {
    if (x_wv.size() != 6) throw FileError(path, "SCAN.X_wv must hold 6 numbers [x y z roll pitch heading]");
    Vector6d x;
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(x_wv[i])) throw FileError(path, "SCAN.X_wv holds a non-finite number");
      x[i] = x_wv[i];
    }
    out.x_wv = x;
  }

  // XYZ is 3 x N; MATLAB stores it column-major, point after point.
  matvar_t* xyz_var = Mat_VarGetStructFieldByName(scan.get(), "XYZ", 0);
  if (xyz_var == nullptr) throw FileError(path, "SCAN has no field XYZ");
  if (xyz_var->rank != 2 || xyz_var->dims[0] != 3)
    throw FileError(path, "SCAN.XYZ must be 3 x N (one column per point)");
  if (!with_points) return out;
  const std::vector<double> xyz = RequiredField(scan.get(), "XYZ", path);
  const std::size_t n = xyz.size() / 3;
  bool has_reflectivity = false;
  const std::vector<double> reflectivity = NumericField(scan.get(), "reflectivity", path, &has_reflectivity);
  if (has_reflectivity && reflectivity.size() != n)
    throw FileError(path, "SCAN.reflectivity has " + std::to_string(reflectivity.size()) + " values for " +
                              std::to_string(n) + " points");
  out.scan.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = xyz.data() + 3 * i;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    pcl::PointXYZI point;
    point.x = static_cast<float>(p[0]);
    point.y = static_cast<float>(p[1]);
    point.z = static_cast<float>(p[2]);
    point.intensity = 0.0f;
    if (has_reflectivity) {
      if (!std::isfinite(reflectivity[i]))
        throw FileError(path, "SCAN.reflectivity is not finite at point " + std::to_string(i));
      point.intensity = static_cast<float>(reflectivity[i] / 255.0);
    }
    out.scan.points.push_back(point);
  }
  return out;
}

void WriteFordMatScan(const FordMatScan& scan, const std::string& path, bool compressed) {
  SilenceMatio();
  std::unique_ptr<mat_t, MatCloser> mat(Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5));
  if (!mat) throw FileError(path, "cannot create .mat file");
  const char* fields[] = {"XYZ", "reflectivity", "timestamp_laser", "timestamp_camera", "image_index", "X_wv"};
  const unsigned num_fields = scan.x_wv ? 6 : 5;
  std::size_t dims[2] = {1, 1};
  std::unique_ptr<matvar_t, VarFreer> var(Mat_VarCreateStruct("SCAN", 2, dims, fields, num_fields));
  if (!var) throw FileError(path, "cannot create the SCAN struct");
  const std::size_t n = scan.scan.points.size();
  std::vector<double> xyz, reflectivity;
  for (const pcl::PointXYZI& p : scan.scan.points) {
    xyz.insert(xyz.end(), {p.x, p.y, p.z});
    reflectivity.push_back(p.intensity * 255.0);
  }
  Mat_VarSetStructFieldByName(var.get(), "XYZ", 0, DoubleVar("XYZ", 3, n, xyz));
  Mat_VarSetStructFieldByName(var.get(), "reflectivity", 0, DoubleVar("reflectivity", n, 1, reflectivity));
  Mat_VarSetStructFieldByName(var.get(), "timestamp_laser", 0,
                              DoubleVar("timestamp_laser", 1, 1, {scan.timestamp_laser_us}));
  Mat_VarSetStructFieldByName(var.get(), "timestamp_camera", 0,
                              DoubleVar("timestamp_camera", 1, 1, {scan.timestamp_camera_us}));
  Mat_VarSetStructFieldByName(var.get(), "image_index", 0,
                              DoubleVar("image_index", 1, 1, {static_cast<double>(scan.image_index)}));
  if (scan.x_wv) {
    const std::vector<double> x(scan.x_wv->data(), scan.x_wv->data() + 6);
    Mat_VarSetStructFieldByName(var.get(), "X_wv", 0, DoubleVar("X_wv", 6, 1, x));
  }
  if (Mat_VarWrite(mat.get(), var.get(), compressed ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE) != 0) throw FileError(path, "cannot write SCAN");
}

#endif

}  // namespace pdlvo
