// A game's dialogue table: one "id<TAB>text" per line, each line spoken into its own file
// named by its id (facies say --batch). A third column names the line's recording: its text is
// then the recording's transcript (or a dialog hint), and may be empty (recognised).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace facies {

struct DialogueLine {
  std::string id;    // letters, digits, '_', '-' and '.', not first; at most limits::kMaxIdLength
  std::string text;  // at most limits::kMaxSpeechTextBytes; may be empty with a recording
  // The line's recording, or empty; ReadDialogueTable makes a relative one relative to the
  // table's folder.
  std::filesystem::path recording;
};

// At most this many lines in one table.
inline constexpr size_t kMaxDialogueLines = 100000;

// Parses the table: '#' lines and empty lines are skipped, "\r\n" is accepted. Throws
// facies::Error naming `source`:line when a line has no tab, an id is not a safe file name, too
// long or repeated, a text is too long or empty without a recording, a recording column is
// empty, or there are no lines or too many.
std::vector<DialogueLine> ParseDialogueTable(std::string_view text, std::string_view source);
// The same from a file.
std::vector<DialogueLine> ReadDialogueTable(const std::filesystem::path& path);

}  // namespace facies
