#include "facies/speech/dialogue_table.h"

#include <set>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/limits.h"

namespace facies {

std::vector<DialogueLine> ParseDialogueTable(std::string_view content,
                                             std::string_view source_view) {
  const std::string source(source_view);
  std::vector<DialogueLine> lines;
  std::set<std::string> ids;
  size_t begin = 0;
  for (int number = 1; begin < content.size(); ++number) {
    size_t end = content.find('\n', begin);
    if (end == std::string_view::npos) end = content.size();
    std::string_view line = content.substr(begin, end - begin);
    begin = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    const std::string where = source + ":" + std::to_string(number);
    if (tab == std::string_view::npos) throw Error(where + ": expected id<TAB>text");
    DialogueLine entry{std::string(line.substr(0, tab)), std::string(line.substr(tab + 1)), {}};
    // A third column: the line's recording (its text, if any, is then its transcript).
    if (const size_t second = entry.text.find('\t'); second != std::string::npos) {
      const std::string recording = entry.text.substr(second + 1);
      entry.text.resize(second);
      if (recording.empty() || recording.find('\t') != std::string::npos)
        throw Error(where + ": expected id<TAB>text<TAB>recording (one recording file)");
      entry.recording = recording;
    }
    if (entry.text.find_first_not_of(" ") == std::string::npos) entry.text.clear();
    if (entry.text.empty() && entry.recording.empty())
      throw Error(where + ": no text (expected id<TAB>text, or id<TAB><TAB>recording)");
    if (entry.id.empty() ||
        entry.id.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
            std::string::npos ||
        entry.id[0] == '.') {
      throw Error(where + ": id '" + Excerpt(entry.id) +
                  "' must be letters, digits, '_', '-' or '.' (it names the output file)");
    }
    if (entry.id.size() > limits::kMaxIdLength) {
      throw Error(where + ": id '" + Excerpt(entry.id) + "' is " + std::to_string(entry.id.size()) +
                  " characters, more than the " + std::to_string(limits::kMaxIdLength) +
                  " a file name takes here");
    }
    if (entry.text.size() > limits::kMaxSpeechTextBytes) {
      throw Error(where + ": the text is " + std::to_string(entry.text.size()) +
                  " bytes, more than the " + std::to_string(limits::kMaxSpeechTextBytes) +
                  " facies speaks at once");
    }
    if (!ids.insert(entry.id).second) throw Error(where + ": id '" + entry.id + "' repeats");
    if (lines.size() >= kMaxDialogueLines) {
      throw Error(where + ": more than " + std::to_string(kMaxDialogueLines) +
                  " lines; split the table");
    }
    lines.push_back(std::move(entry));
  }
  if (lines.empty()) throw Error(source + ": no lines (expected id<TAB>text per line)");
  return lines;
}

std::vector<DialogueLine> ReadDialogueTable(const std::filesystem::path& path) {
  std::vector<DialogueLine> lines = ParseDialogueTable(ReadFileToString(path), path.string());
  for (DialogueLine& line : lines) {
    if (!line.recording.empty() && line.recording.is_relative())
      line.recording = path.parent_path() / line.recording;
  }
  return lines;
}

}  // namespace facies
