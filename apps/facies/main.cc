// facies: the command-line tool. This file is only the table of verbs; each verb lives in
// commands/<verb>.cc and calls the library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "facies/core/error.h"

namespace {

// The verb table, in the order `facies --help` lists them. A verb that calls an optional
// module is here only where the build has it (FACIES_WITH_*, apps/facies/CMakeLists.txt).
constexpr void (*kVerbs[])(CLI::App&) = {
    facies::cli::AddInfoCommand,     facies::cli::AddConvertCommand, facies::cli::AddHeadCommand,
    facies::cli::AddPoseCommand,     facies::cli::AddRigCommand,
    facies::cli::AddAnimateCommand,  facies::cli::AddTrackCommand,
#if FACIES_WITH_RENDER
    facies::cli::AddRenderCommand,
#endif
#if FACIES_WITH_RENDER && FACIES_WITH_CALIBRATE
    facies::cli::AddSheetCommand,
#endif
#if FACIES_WITH_SPEECH && FACIES_WITH_RENDER
    facies::cli::AddSayCommand,
#endif
#if FACIES_WITH_SPEECH
    facies::cli::AddVoicesCommand,
#endif
#if FACIES_WITH_LIVE
    facies::cli::AddLiveCommand,
#endif
#if FACIES_WITH_CAPTURE
    facies::cli::AddCaptureCommands,
#endif
#if FACIES_WITH_STUDIO
    facies::cli::AddStudioCommand,
#endif
    facies::cli::AddSurfaceCommands,
};

// A verb this build left out, and the CMake options that bring it back.
struct LeftOut {
  const char* verb;  // one word, or a verb and its subcommand ("rig calibrate")
  const char* options;
};

std::vector<LeftOut> LeftOutVerbs() {
  std::vector<LeftOut> verbs;
  [[maybe_unused]] const auto add = [&](const char* verb, const char* options) {
    verbs.push_back({verb, options});
  };
#if !FACIES_WITH_CALIBRATE
  add("rig calibrate", "-DFACIES_WITH_CAPTURE=ON");
#endif
#if !FACIES_WITH_RENDER
  add("render", "-DFACIES_WITH_RENDER=ON");
#endif
#if !(FACIES_WITH_RENDER && FACIES_WITH_CALIBRATE)
  add("sheet", "-DFACIES_WITH_RENDER=ON -DFACIES_WITH_CAPTURE=ON");
#endif
#if !(FACIES_WITH_SPEECH && FACIES_WITH_RENDER)
  add("say", "-DFACIES_WITH_SPEECH=ON -DFACIES_WITH_RENDER=ON");
#endif
#if !FACIES_WITH_SPEECH
  add("voices", "-DFACIES_WITH_SPEECH=ON");
#endif
#if !FACIES_WITH_LIVE
  add("live", "-DFACIES_WITH_SPEECH=ON -DFACIES_WITH_LIVE=ON");
#endif
#if !FACIES_WITH_CAPTURE
  add("calibrate", "-DFACIES_WITH_CAPTURE=ON");
  add("triangulate", "-DFACIES_WITH_CAPTURE=ON");
  add("reconstruct", "-DFACIES_WITH_CAPTURE=ON");
#endif
#if !FACIES_WITH_STUDIO
  add("studio", "-DFACIES_WITH_STUDIO=ON -DFACIES_WITH_SPEECH=ON -DFACIES_WITH_RENDER=ON");
#endif
  return verbs;
}

// Whether the command line starts with the words of `verb`.
bool Names(const char* verb, int argc, char** argv) {
  std::string words;
  for (int i = 1; i < argc; ++i) {
    words += argv[i];
    if (words == verb) return true;
    if (std::strncmp(verb, words.c_str(), words.size()) != 0) return false;
    words += ' ';
  }
  return false;
}

// The footer of `facies --help` that lists the verbs left out.
std::string LeftOutFooter(const std::vector<LeftOut>& left_out) {
  std::string footer = "Left out of this build (configure with the options to have them):";
  for (const LeftOut& verb : left_out) {
    const size_t width = std::strlen(verb.verb);
    footer += "\n  " + std::string(verb.verb) + std::string(width < 16 ? 16 - width : 1, ' ');
    footer += verb.options;
  }
  return footer;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app(
        "facies: a facial animation engine. Run 'facies VERB --help' for a verb's options.",
        "facies");
    app.set_version_flag("--version", "facies " FACIES_VERSION);
    app.require_subcommand(1);
    for (auto add : kVerbs) add(app);
    const std::vector<LeftOut> left_out = LeftOutVerbs();
    if (!left_out.empty()) app.footer(LeftOutFooter(left_out));
    for (const LeftOut& verb : left_out) {
      if (Names(verb.verb, argc, argv)) {
        std::fprintf(stderr,
                     "facies: error: '%s' is not in this build of facies (configure with %s)\n",
                     verb.verb, verb.options);
        return 2;
      }
    }
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      // Help and version exit 0; every usage error exits 2.
      const int code = app.exit(e);
      return code == 0 ? 0 : 2;
    }
  } catch (const facies::Error& e) {
    std::fprintf(stderr, "facies: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facies: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
