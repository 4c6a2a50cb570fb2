#pragma once
// A flat JSON object writer for machine-readable tool results: keys keep
// their insertion order, strings are escaped, doubles are printed with %.17g
// (they read back bit for bit) and non-finite doubles become null.
//
//   JsonObjectWriter json;
//   json.AddString("metric", "ape");
//   json.AddNumber("rmse", 1.3);
//   json.WriteFile("result.json");  // {"metric": "ape", "rmse": 1.3}
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "common/errors.h"

namespace pdlvo {

class JsonObjectWriter {
 public:
  void AddString(const std::string& key, const std::string& value) {
    members_.emplace_back(key, Quote(value));
  }
  void AddNumber(const std::string& key, double value) {
    if (!std::isfinite(value)) {
      members_.emplace_back(key, "null");
      return;
    }
    char text[32];
    std::snprintf(text, sizeof(text), "%.17g", value);
    members_.emplace_back(key, text);
  }
  void AddInteger(const std::string& key, int64_t value) {
    members_.emplace_back(key, std::to_string(value));
  }
  void AddBool(const std::string& key, bool value) {
    members_.emplace_back(key, value ? "true" : "false");
  }
  // Already-formatted JSON (e.g. a nested array of numbers).
  void AddRaw(const std::string& key, const std::string& json) { members_.emplace_back(key, json); }
  // A nested object.
  void AddObject(const std::string& key, const JsonObjectWriter& object) {
    std::string item = object.ToString();
    item.pop_back();  // the trailing newline
    members_.emplace_back(key, item);
  }
  // A list of objects, for nested results.
  void AddObjectArray(const std::string& key, const std::vector<JsonObjectWriter>& objects) {
    std::string text = "[";
    for (size_t i = 0; i < objects.size(); ++i) {
      std::string item = objects[i].ToString();
      item.pop_back();  // the trailing newline
      text += (i == 0 ? "" : ", ") + item;
    }
    members_.emplace_back(key, text + "]");
  }

  // The object, one member a line, ending with a newline.
  std::string ToString() const {
    std::string out = "{";
    for (size_t i = 0; i < members_.size(); ++i) {
      out += i == 0 ? "\n  " : ",\n  ";
      out += Quote(members_[i].first) + ": " + members_[i].second;
    }
    out += members_.empty() ? "}\n" : "\n}\n";
    return out;
  }

  // Throws InputError if the file cannot be written.
  void WriteFile(const std::string& path) const {
    std::ofstream out(path);
    out << ToString();
    out.flush();
    if (!out) throw FileError(path, "cannot write JSON file");
  }

  static std::string Quote(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
      switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char escaped[8];
            std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
            out += escaped;
          } else {
            out += c;  // UTF-8 bytes pass through unchanged
          }
      }
    }
    return out + "\"";
  }

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

}  // namespace pdlvo
