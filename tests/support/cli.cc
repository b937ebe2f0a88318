#include "support/cli.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>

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

int Shell(const std::string& command, const TempDir& dir) {
  const int status = std::system(("cd '" + dir.path().string() + "' && " + command).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace facies::test
