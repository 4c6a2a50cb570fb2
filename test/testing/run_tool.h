#pragma once
// Runs one of the project's tools as a user would, from the shell, and keeps
// what it printed.
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "testing/read_text.h"
#include "testing/temp_dir.h"

namespace pdlvo::testing {

struct ToolRun {
  int exit_code = -1;  // -1 if the tool did not exit normally
  std::string out, err;
};

// `tool` (a path) with `args` (shell words, quoted by the caller where they
// need it), its stdout and stderr captured in files of `dir`.
inline ToolRun RunTool(const TempDir& dir, const std::string& tool, const std::string& args) {
  const std::string command =
      "'" + tool + "' " + args + " >'" + dir.File("stdout") + "' 2>'" + dir.File("stderr") + "'";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(dir.File("stdout")), ReadText(dir.File("stderr"))};
}

}  // namespace pdlvo::testing
