// Parametrisation on top of the muscles: FACS action units (Ekman and Friesen 1978), the
// emotions as action-unit prototypes (EMFACS, Friesen and Ekman 1983), and ARKit's 52
// blendshapes, each turned into rig parameters through the rig file's tables.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "facies/rig/rig.h"

namespace facies {

// An action unit with an intensity in [0, 1] and a side: 'L' or 'R' (the subject's own) moves
// only that side's muscles and half of the unpaired ones; 0 both sides.
struct ActionUnit {
  int number = 0;
  float intensity = 1.0f;
  char side = 0;
};

// The action units every rig should define (a test checks the default rig has them all).
inline constexpr std::array<int, 31> kFacsActionUnits = {1,  2,  4,  5,  6,  7,  9,  10, 11, 12, 13,
                                                         14, 15, 16, 17, 18, 20, 22, 23, 24, 25, 26,
                                                         27, 28, 43, 45, 46, 61, 62, 63, 64};

// "12", "L12", "R12", "AU12" with an intensity "0.8" or a FACS letter A-E (trace 0.2, slight
// 0.4, marked 0.6, severe 0.8, maximum 1.0). Throws facies::Error naming what is wrong.
ActionUnit ParseActionUnit(std::string_view name, std::string_view intensity);
float FacsIntensity(std::string_view letter_or_number);

enum class Emotion {
  kNeutral,
  kHappiness,
  kSadness,
  kSurprise,
  kFear,
  kAnger,
  kDisgust,
  kContempt
};
inline constexpr std::array<Emotion, 8> kEmotions = {
    Emotion::kNeutral, Emotion::kHappiness, Emotion::kSadness, Emotion::kSurprise,
    Emotion::kFear,    Emotion::kAnger,     Emotion::kDisgust, Emotion::kContempt};
const char* ToString(Emotion emotion);  // "happiness"
// Throws facies::Error listing the emotions, with close matches.
Emotion EmotionFromString(std::string_view name);
// The EMFACS prototype of an emotion at an intensity in [0, 1] (see docs/expressions.md):
// happiness 6+12; sadness 1+4+15; surprise 1+2+5+26; fear 1+2+4+5+7+20+26; anger 4+5+7+23;
// disgust 9+15+16; contempt R12A+R14A; neutral none.
std::vector<ActionUnit> EmotionActionUnits(Emotion emotion, float intensity);

// ARKit's 52 blendshape names, in ARKit's order (exact spelling).
const std::vector<std::string>& ArkitBlendshapeNames();

// The 15 visemes of the Meta/Oculus set, in its order: sil PP FF TH DD kk CH SS nn RR aa E ih
// oh ou (docs/speech.md says which sounds each stands for).
const std::vector<std::string>& VisemeNames();

// The rig parameters an expression name moves, with their weights at value 1: a rig
// parameter ("jaw_open"), "au:12" / "au:L12", "emotion:happiness" or "arkit:jawOpen". Throws
// facies::Error with close matches for an unknown name.
std::vector<std::pair<int, float>> ResolveExpression(const Rig& rig, std::string_view name);

// One side of a recipe ('L' or 'R', the subject's own), as a one-sided action unit uses it:
// that side's entries, the unpaired ones (no "left" or "right" in the name) at half weight, a
// one-sided entry of the other side (a wink) through its mirror image, and the other side's
// paired entries at 0.
ParamConfig OneSideOf(const ParamConfig& config, char side);

// Builds rig parameters from expressions: contributions add up, and Finish() clamps every
// parameter to its range. Unknown names throw facies::Error with close matches. Keeps a
// reference to the rig: `rig` must outlive the builder.
class ExpressionBuilder {
 public:
  explicit ExpressionBuilder(const Rig& rig);
  void AddActionUnit(const ActionUnit& unit);
  void AddEmotion(Emotion emotion, float intensity);
  void AddArkit(std::string_view name, float weight);
  void AddViseme(std::string_view name, float weight);
  void AddParam(std::string_view name, float value);
  RigParams Finish() const;
  // The sums before clamping.
  const RigParams& raw() const { return params_; }

 private:
  void AddConfig(const ParamConfig& config, float scale, char side, const std::string& what);
  const Rig& rig_;
  RigParams params_;
};

}  // namespace facies
