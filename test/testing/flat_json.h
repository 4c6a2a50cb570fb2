#pragma once
// Reads the flat JSON objects our tools write (JsonObjectWriter).
#include <map>
#include <regex>
#include <string>

namespace pdlvo::testing {

// The members of a flat JSON object: numbers as text, strings unquoted.
inline std::map<std::string, std::string> ParseFlatJson(const std::string& text) {
  std::map<std::string, std::string> members;
  const std::regex member(R"re("([^"]+)"\s*:\s*("([^"]*)"|[^,\s}]+))re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), member); it != std::sregex_iterator(); ++it) {
    members[(*it)[1]] = (*it)[3].matched ? (*it)[3].str() : (*it)[2].str();
  }
  return members;
}

}  // namespace pdlvo::testing
