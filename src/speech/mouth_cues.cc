#include "facies/speech/mouth_cues.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace facies {
namespace {

bool StartsWithAny(const std::string& ipa, std::initializer_list<const char*> prefixes) {
  for (const char* prefix : prefixes) {
    if (ipa.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

// The Rhubarb shape of a viseme; the phoneme tells apart what one viseme merges (n and l,
// "father" and "cat").
char ShapeOf(Viseme viseme, const std::string& ipa) {
  switch (viseme) {
    case Viseme::kSil:
      return 'X';
    case Viseme::kPP:
      return 'A';
    case Viseme::kFF:
      return 'G';
    case Viseme::kNn:
      return StartsWithAny(ipa, {"l", "ɫ", "ʎ", "ɭ"}) ? 'H' : 'B';
    case Viseme::kTH:
    case Viseme::kDD:
    case Viseme::kKk:
    case Viseme::kCH:
    case Viseme::kSS:
    case Viseme::kIh:
      return 'B';
    case Viseme::kAa:
      return StartsWithAny(ipa, {"a", "ɑ"}) ? 'D' : 'C';
    case Viseme::kE:
      return 'C';
    case Viseme::kRR:
    case Viseme::kOh:
      return 'E';
    case Viseme::kOu:
      return 'F';
  }
  return 'B';
}

char Basic(char shape, bool extended) {
  if (extended) return shape;
  return shape == 'G' ? 'B' : shape == 'H' ? 'C' : shape == 'X' ? 'A' : shape;
}

double Round2(double t) { return std::round(t * 100.0) / 100.0; }

}  // namespace

std::vector<MouthCue> MouthCues(const VisemeSequence& visemes, const std::vector<Phoneme>& phonemes,
                                double duration, const MouthCueOptions& options) {
  std::vector<MouthCue> cues;
  for (const VisemeSegment& segment : visemes.segments) {
    const std::string& ipa =
        segment.phoneme >= 0 && segment.phoneme < static_cast<int>(phonemes.size())
            ? phonemes[segment.phoneme].ipa
            : std::string();
    const char shape = Basic(ShapeOf(segment.viseme, ipa), options.extended);
    const double start = Round2(segment.start), end = Round2(std::min(segment.end, duration));
    if (end <= start) continue;
    // The same shape goes on; a shape too short to see lets the shape before hold (closures
    // stay).
    if (!cues.empty() &&
        (cues.back().shape == shape || (end - start < options.min_duration && shape != 'A'))) {
      cues.back().end = end;
    } else {
      if (!cues.empty()) cues.back().end = start;
      cues.push_back({start, end, shape});
    }
  }
  const char closed = Basic('X', options.extended);
  if (cues.empty()) return {{0.0, Round2(duration), closed}};
  cues.front().start = 0.0;
  if (cues.back().shape != closed) {
    cues.push_back({cues.back().end, Round2(duration), closed});
  }
  cues.back().end = Round2(duration);
  return cues;
}

std::string MouthCuesTsv(const std::vector<MouthCue>& cues, double duration) {
  std::string out;
  char line[64];
  for (const MouthCue& cue : cues) {
    std::snprintf(line, sizeof line, "%.2f\t%c\n", cue.start, cue.shape);
    out += line;
  }
  // The closing line at the end, unless the last cue already starts there.
  if (cues.empty() || cues.back().start < Round2(duration)) {
    const char last = cues.empty() ? 'X' : cues.back().shape;
    std::snprintf(line, sizeof line, "%.2f\t%c\n", Round2(duration), last);
    out += line;
  }
  return out;
}

std::string MouthCuesJson(const std::vector<MouthCue>& cues, double duration,
                          const std::string& sound_file) {
  nlohmann::ordered_json root;
  root["metadata"] = {{"soundFile", sound_file}, {"duration", Round2(duration)}};
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const MouthCue& cue : cues) {
    list.push_back({{"start", cue.start}, {"end", cue.end}, {"value", std::string(1, cue.shape)}});
  }
  root["mouthCues"] = std::move(list);
  return root.dump(2) + "\n";
}

}  // namespace facies
