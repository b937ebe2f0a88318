// facies voices [--variants]: the espeak-ng voices 'say --voice' takes.
#include <cstdio>

#include "commands/commands.h"
#include "facies/speech/synthesizer.h"

namespace facies::cli {

void AddVoicesCommand(CLI::App& app) {
  auto variants = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand("voices", "List the espeak-ng voices for 'say --voice'");
  command->add_flag("--variants", *variants, "List the variants (say --voice en-us+f3)");
  command->callback([variants] {
    if (*variants) {
      for (const std::string& variant : ListVoiceVariants()) std::printf("%s\n", variant.c_str());
      return;
    }
    std::printf("%-16s %-28s %s\n", "language", "name", "identifier");
    for (const VoiceInfo& voice : ListVoices()) {
      std::printf("%-16s %-28s %s\n", voice.languages.empty() ? "" : voice.languages[0].c_str(),
                  voice.name.c_str(), voice.identifier.c_str());
    }
  });
}

}  // namespace facies::cli
