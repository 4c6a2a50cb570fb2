#pragma once
// Strict reading of YAML files: every error names the file and the key, and
// keys nobody asked for are errors (a typo in a config must not pass silently).
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "common/errors.h"

namespace pdlvo {

// Parses a whole file; a missing file or a syntax error raises InputError.
YAML::Node LoadYamlFile(const std::string& path);

// Parses YAML text held in memory; `source` names it in error messages.
YAML::Node ParseYamlText(const std::string& text, const std::string& source);

// A YAML map whose keys are consumed one by one. `where` names the file and the
// position inside it (e.g. "rig.yaml: cameras[2]") for error messages.
class StrictYamlMap {
 public:
  StrictYamlMap(const YAML::Node& node, std::string where);

  bool Has(const std::string& key) const;
  const std::string& where() const { return where_; }

  double GetDouble(const std::string& key);  // finite, else an error
  double GetDouble(const std::string& key, double default_value);
  int GetInt(const std::string& key);
  int GetInt(const std::string& key, int default_value);
  std::string GetString(const std::string& key);
  std::string GetString(const std::string& key, const std::string& default_value);
  bool GetBool(const std::string& key, bool default_value);
  // Within [min, max]; else an error naming the key and the limits.
  double GetDoubleInRange(const std::string& key, double default_value, double min, double max);
  int GetIntInRange(const std::string& key, int default_value, int min, int max);
  // Positive (and finite).
  double GetPositiveDouble(const std::string& key, double default_value);
  // A flat sequence of integers (possibly empty: `[]`).
  std::vector<int> GetInts(const std::string& key, const std::vector<int>& default_value);
  // A flat sequence of `count` finite numbers (count < 0: any length).
  std::vector<double> GetDoubles(const std::string& key, int count = -1);
  // The raw node of a key (marks it as used); an error if missing.
  YAML::Node GetNode(const std::string& key);

  // Raises InputError listing the keys that were never asked for.
  void RejectUnknownKeys() const;

  // Raises "<where>: key '<key>' <problem>", for checks the getters cannot make.
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

 private:
  YAML::Node Required(const std::string& key);

  YAML::Node node_;
  std::string where_;
  std::set<std::string> used_;
};

// The shortest decimal text that reads back as exactly `value` (e.g. 0.1, 25,
// 1e-08), for files that people read and programs must reproduce.
std::string ExactNumberText(double value);

}  // namespace pdlvo
