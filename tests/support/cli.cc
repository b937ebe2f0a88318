#include "support/cli.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace facies::test {

CliRun Facies(const std::string& args, const TempDir& dir, const std::string& prefix) {
  const std::string err_path = (dir / ".stderr").string();
  const std::string command = "cd '" + dir.path().string() + "' && " + prefix + " '" +
                              FACIES_CLI_PATH "' " + args + " 2>'" + err_path + "'";
  CliRun run;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = ReadBytes(err_path);
  std::filesystem::remove(err_path);
  return run;
}

bool InThisBuild(const std::string& args) {
  // The lines after the footer's heading: "  VERB [SUBCOMMAND]   -DFACIES_WITH_...=ON ...".
  static const std::vector<std::string> left_out = [] {
    std::vector<std::string> verbs;
    const TempDir dir;
    std::istringstream help(Facies("--help", dir).out);
    bool listing = false;
    for (std::string line; std::getline(help, line);) {
      if (line.starts_with("Left out of this build")) {
        listing = true;
      } else if (listing && line.starts_with("  ") && line.find(" -D") != std::string::npos) {
        std::string verb = line.substr(2, line.find(" -D") - 2);
        verb.erase(verb.find_last_not_of(' ') + 1);
        verbs.push_back(verb);
      }
    }
    return verbs;
  }();
  for (const std::string& verb : left_out) {
    if (args == verb || args.starts_with(verb + " ")) return false;
  }
  return true;
}

int Shell(const std::string& command, const TempDir& dir) {
  const int status = std::system(("cd '" + dir.path().string() + "' && " + command).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace facies::test
