// Running the facies program as a user does, for the CLI tests.
#pragma once

#include <string>

#include "support/test_meshes.h"

namespace facies::test {

struct CliRun {
  int code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `facies ARGS` (a shell-quoted argument string) in `dir`; `prefix` goes before the
// program in the same shell ("ulimit -v N; timeout 60").
CliRun Facies(const std::string& args, const TempDir& dir, const std::string& prefix = "");

// Runs a shell command in `dir`; returns its exit code.
int Shell(const std::string& command, const TempDir& dir);

}  // namespace facies::test
