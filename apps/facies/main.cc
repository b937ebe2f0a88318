// facies: the command-line tool. This file is only the table of verbs; each verb lives in
// commands/<verb>.cc and calls the library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands/commands.h"
#include "facies/core/error.h"

namespace {

// The verb table, in the order `facies --help` lists them.
constexpr void (*kVerbs[])(CLI::App&) = {
    facies::cli::AddInfoCommand,   facies::cli::AddConvertCommand,  facies::cli::AddHeadCommand,
    facies::cli::AddPoseCommand,   facies::cli::AddRigCommand,      facies::cli::AddAnimateCommand,
    facies::cli::AddRenderCommand, facies::cli::AddSheetCommand,    facies::cli::AddSayCommand,
    facies::cli::AddVoicesCommand, facies::cli::AddCaptureCommands,
    facies::cli::AddSurfaceCommands,
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("facies: a facial animation engine. Run 'facies VERB --help' for a verb's options.",
               "facies");
  app.set_version_flag("--version", "facies " FACIES_VERSION);
  app.require_subcommand(1);
  for (auto add : kVerbs) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version exit 0; every usage error exits 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const facies::Error& e) {
    std::fprintf(stderr, "facies: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facies: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
