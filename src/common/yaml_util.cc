#include "common/yaml_util.h"

#include "common/read_file.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

namespace pdlvo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string RangeText(const std::string& min, const std::string& max, bool unbounded_above) {
  return unbounded_above ? "must be at least " + min : "must be within [" + min + ", " + max + "]";
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) { return ParseYamlText(ReadFileBytes(path), path); }

YAML::Node ParseYamlText(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(source, std::string("YAML syntax error: ") + e.what());
  } catch (const std::exception& e) {
    throw FileError(source, std::string("cannot read YAML: ") + e.what());
  }
}

StrictYamlMap::StrictYamlMap(const YAML::Node& node, std::string where)
    : node_(node), where_(std::move(where)) {
  if (!node_.IsMap()) throw InputError(where_ + ": expected a map of keys");
}

bool StrictYamlMap::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

YAML::Node StrictYamlMap::Required(const std::string& key) {
  const YAML::Node value = node_[key];
  if (!value) throw InputError(where_ + ": missing key '" + key + "'");
  used_.insert(key);
  return value;
}

YAML::Node StrictYamlMap::GetNode(const std::string& key) { return Required(key); }

double StrictYamlMap::GetDouble(const std::string& key) {
  const YAML::Node value = Required(key);
  double v;
  try {
    v = value.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(where_ + ": key '" + key + "' is not a number");
  }
  if (!std::isfinite(v)) throw InputError(where_ + ": key '" + key + "' is not finite");
  return v;
}

double StrictYamlMap::GetDouble(const std::string& key, double default_value) {
  return Has(key) ? GetDouble(key) : default_value;
}

int StrictYamlMap::GetInt(const std::string& key) {
  const YAML::Node value = Required(key);
  try {
    return value.as<int>();
  } catch (const YAML::Exception&) {
    throw InputError(where_ + ": key '" + key + "' is not an integer");
  }
}

int StrictYamlMap::GetInt(const std::string& key, int default_value) {
  return Has(key) ? GetInt(key) : default_value;
}

std::string StrictYamlMap::GetString(const std::string& key) {
  const YAML::Node value = Required(key);
  if (!value.IsScalar()) throw InputError(where_ + ": key '" + key + "' is not a string");
  return value.as<std::string>();
}

std::string StrictYamlMap::GetString(const std::string& key, const std::string& default_value) {
  return Has(key) ? GetString(key) : default_value;
}

bool StrictYamlMap::GetBool(const std::string& key, bool default_value) {
  if (!Has(key)) return default_value;
  const YAML::Node value = Required(key);
  try {
    return value.as<bool>();
  } catch (const YAML::Exception&) {
    throw InputError(where_ + ": key '" + key + "' is not true/false");
  }
}

double StrictYamlMap::GetDoubleInRange(const std::string& key, double default_value, double min, double max) {
  const double v = GetDouble(key, default_value);
  if (v < min || v > max)
    Fail(key, RangeText(ExactNumberText(min), ExactNumberText(max), max == kInf) + " (is " + ExactNumberText(v) + ")");
  return v;
}

int StrictYamlMap::GetIntInRange(const std::string& key, int default_value, int min, int max) {
  const int v = GetInt(key, default_value);
  if (v < min || v > max)
    Fail(key, RangeText(std::to_string(min), std::to_string(max), max == std::numeric_limits<int>::max()) + " (is " +
                  std::to_string(v) + ")");
  return v;
}

double StrictYamlMap::GetPositiveDouble(const std::string& key, double default_value) {
  const double v = GetDouble(key, default_value);
  if (!(v > 0.0)) Fail(key, "must be positive (is " + ExactNumberText(v) + ")");
  return v;
}

std::vector<int> StrictYamlMap::GetInts(const std::string& key, const std::vector<int>& default_value) {
  if (!Has(key)) return default_value;
  const YAML::Node value = Required(key);
  if (!value.IsSequence()) Fail(key, "is not a list of integers (e.g. [0, 2])");
  std::vector<int> out;
  for (const YAML::Node& item : value) {
    try {
      out.push_back(item.as<int>());
    } catch (const YAML::Exception&) {
      Fail(key, "holds a value that is not an integer");
    }
  }
  return out;
}

std::vector<double> StrictYamlMap::GetDoubles(const std::string& key, int count) {
  const YAML::Node value = Required(key);
  if (!value.IsSequence()) throw InputError(where_ + ": key '" + key + "' is not a list of numbers");
  if (count >= 0 && static_cast<int>(value.size()) != count) {
    std::ostringstream msg;
    msg << where_ << ": key '" << key << "' has " << value.size() << " numbers, expected " << count;
    throw InputError(msg.str());
  }
  std::vector<double> out;
  for (const YAML::Node& item : value) {
    double v;
    try {
      v = item.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where_ + ": key '" + key + "' holds a value that is not a number");
    }
    if (!std::isfinite(v)) throw InputError(where_ + ": key '" + key + "' holds a value that is not finite");
    out.push_back(v);
  }
  return out;
}

void StrictYamlMap::RejectUnknownKeys() const {
  std::string unknown;
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) throw InputError(where_ + ": a key that is not a plain name");
    const std::string key = item.first.as<std::string>();
    if (!used_.count(key)) unknown += (unknown.empty() ? "'" : ", '") + key + "'";
  }
  if (!unknown.empty()) throw InputError(where_ + ": unknown key(s) " + unknown);
}

void StrictYamlMap::Fail(const std::string& key, const std::string& problem) const {
  throw InputError(where_ + ": key '" + key + "' " + problem);
}

std::string ExactNumberText(double value) {
  char text[32];
  const std::to_chars_result end = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, end.ptr);
}

}  // namespace pdlvo
