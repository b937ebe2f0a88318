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

// Whether this build of facies has the verb that `args` starts with ("say 'Hi.' -o x.json",
// "rig calibrate ..."). A build without an optional module (FACIES_WITH_*) leaves verbs out and
// lists them in `facies --help`; the tests of such a verb skip where it is left out. In a full
// build every verb is in, so nothing skips.
bool InThisBuild(const std::string& args);

// Runs a shell command in `dir`; returns its exit code.
int Shell(const std::string& command, const TempDir& dir);

}  // namespace facies::test
