#include "facies/rig/expressions.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/core/names.h"

namespace facies {
namespace {

constexpr const char* kEmotionNames[] = {"neutral", "happiness", "sadness", "surprise",
                                         "fear",    "anger",     "disgust", "contempt"};

const ParamConfig* FindConfig(const std::vector<std::pair<std::string, ParamConfig>>& table,
                              std::string_view name) {
  for (const auto& [key, config] : table) {
    if (key == name) return &config;
  }
  return nullptr;
}

std::vector<std::string> Keys(const std::vector<std::pair<std::string, ParamConfig>>& table) {
  std::vector<std::string> keys;
  for (const auto& entry : table) keys.push_back(entry.first);
  return keys;
}

}  // namespace

float FacsIntensity(std::string_view text) {
  if (text.size() == 1 && text[0] >= 'A' && text[0] <= 'E') return 0.2f * (text[0] - 'A' + 1);
  float value = 0.0f;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() ||
      !std::isfinite(value)) {
    throw Error("intensity '" + Excerpt(text) + "': expected a number 0..1 or a FACS letter A-E");
  }
  return value;
}

ActionUnit ParseActionUnit(std::string_view name, std::string_view intensity) {
  ActionUnit unit;
  std::string_view rest = name;
  if (!rest.empty() && (rest[0] == 'L' || rest[0] == 'R')) {
    unit.side = rest[0];
    rest.remove_prefix(1);
  }
  if (rest.starts_with("AU") || rest.starts_with("au")) rest.remove_prefix(2);
  const auto result = std::from_chars(rest.data(), rest.data() + rest.size(), unit.number);
  if (rest.empty() || result.ec != std::errc() || result.ptr != rest.data() + rest.size() ||
      unit.number <= 0) {
    throw Error("action unit '" + std::string(name) +
                "': expected a number such as 12, L12 or R12");
  }
  unit.intensity = intensity.empty() ? 1.0f : FacsIntensity(intensity);
  return unit;
}

const char* ToString(Emotion emotion) { return kEmotionNames[static_cast<int>(emotion)]; }

Emotion EmotionFromString(std::string_view name) {
  for (Emotion emotion : kEmotions) {
    if (name == ToString(emotion)) return emotion;
  }
  throw Error(
      UnknownNameMessage("emotion", name, {std::begin(kEmotionNames), std::end(kEmotionNames)}) +
      " (known: neutral, happiness, sadness, surprise, fear, anger, disgust, contempt)");
}

std::vector<ActionUnit> EmotionActionUnits(Emotion emotion, float k) {
  auto au = [k](int number, float intensity = 1.0f, char side = 0) {
    return ActionUnit{number, k * intensity, side};
  };
  const float a = FacsIntensity("A");
  switch (emotion) {
    case Emotion::kNeutral:
      return {};
    case Emotion::kHappiness:
      return {au(6), au(12)};
    case Emotion::kSadness:
      return {au(1), au(4), au(15)};
    case Emotion::kSurprise:
      return {au(1), au(2), au(5), au(26)};  // EMFACS lists 5B, and 1+2+5+26 as a variant
    case Emotion::kFear:
      return {au(1), au(2), au(4), au(5), au(7), au(20), au(26)};
    case Emotion::kAnger:
      return {au(4), au(5), au(7), au(23)};
    case Emotion::kDisgust:
      return {au(9), au(15), au(16)};
    case Emotion::kContempt:
      return {au(12, a, 'R'), au(14, a, 'R')};
  }
  return {};
}

const std::vector<std::string>& ArkitBlendshapeNames() {
  static const std::vector<std::string> names = {
      "eyeBlinkLeft",      "eyeLookDownLeft",    "eyeLookInLeft",
      "eyeLookOutLeft",    "eyeLookUpLeft",      "eyeSquintLeft",
      "eyeWideLeft",       "eyeBlinkRight",      "eyeLookDownRight",
      "eyeLookInRight",    "eyeLookOutRight",    "eyeLookUpRight",
      "eyeSquintRight",    "eyeWideRight",       "jawForward",
      "jawLeft",           "jawRight",           "jawOpen",
      "mouthClose",        "mouthFunnel",        "mouthPucker",
      "mouthLeft",         "mouthRight",         "mouthSmileLeft",
      "mouthSmileRight",   "mouthFrownLeft",     "mouthFrownRight",
      "mouthDimpleLeft",   "mouthDimpleRight",   "mouthStretchLeft",
      "mouthStretchRight", "mouthRollLower",     "mouthRollUpper",
      "mouthShrugLower",   "mouthShrugUpper",    "mouthPressLeft",
      "mouthPressRight",   "mouthLowerDownLeft", "mouthLowerDownRight",
      "mouthUpperUpLeft",  "mouthUpperUpRight",  "browDownLeft",
      "browDownRight",     "browInnerUp",        "browOuterUpLeft",
      "browOuterUpRight",  "cheekPuff",          "cheekSquintLeft",
      "cheekSquintRight",  "noseSneerLeft",      "noseSneerRight",
      "tongueOut"};
  return names;
}

ExpressionBuilder::ExpressionBuilder(const Rig& rig) : rig_(rig), params_(rig.Neutral()) {}

ParamConfig OneSideOf(const ParamConfig& config, char side) {
  auto has = [&config](const std::string& name) {
    return std::any_of(config.begin(), config.end(),
                       [&](const auto& entry) { return entry.first == name; });
  };
  ParamConfig out;
  for (const auto& [config_name, value] : config) {
    std::string name = config_name;
    float share = 1.0f;
    const bool left = name.find("left") != std::string::npos,
               right = name.find("right") != std::string::npos;
    const bool wanted = (left && side == 'L') || (right && side == 'R');
    if (left || right) {
      // A one-sided table entry (a wink) serves the other side through its mirror.
      if (!wanted && !has(MirrorName(name)))
        name = MirrorName(name);
      else if (!wanted)
        share = 0.0f;
    } else {
      share = 0.5f;  // an unpaired muscle serves both sides
    }
    out.emplace_back(name, share * value);
  }
  return out;
}

void ExpressionBuilder::AddConfig(const ParamConfig& config, float scale, char side,
                                  const std::string& what) {
  const ParamConfig sided = side != 0 ? OneSideOf(config, side) : ParamConfig();
  for (const auto& [name, value] : side != 0 ? sided : config) {
    const int index = rig_.FindParam(name);
    if (index < 0) throw Error(what + " names unknown rig parameter '" + name + "'");
    params_.values[index] += scale * value;
  }
}

void ExpressionBuilder::AddActionUnit(const ActionUnit& unit) {
  const std::string key = std::to_string(unit.number);
  const ParamConfig* config = FindConfig(rig_.spec().action_units, key);
  if (config == nullptr) {
    throw Error(UnknownNameMessage("action unit", key, Keys(rig_.spec().action_units)) +
                " (this rig defines " + std::to_string(rig_.spec().action_units.size()) +
                "; see 'facies rig info')");
  }
  AddConfig(*config, unit.intensity, unit.side, "action unit " + key);
}

void ExpressionBuilder::AddEmotion(Emotion emotion, float intensity) {
  for (const ActionUnit& unit : EmotionActionUnits(emotion, intensity)) AddActionUnit(unit);
}

void ExpressionBuilder::AddArkit(std::string_view name, float weight) {
  const ParamConfig* config = FindConfig(rig_.spec().arkit, name);
  if (config == nullptr)
    throw Error(UnknownNameMessage("ARKit blendshape", name, ArkitBlendshapeNames()));
  AddConfig(*config, weight, 0, "ARKit blendshape " + std::string(name));
}

const std::vector<std::string>& VisemeNames() {
  static const std::vector<std::string> names = {"sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS",
                                                 "nn",  "RR", "aa", "E",  "ih", "oh", "ou"};
  return names;
}

void ExpressionBuilder::AddViseme(std::string_view name, float weight) {
  const ParamConfig* config = FindConfig(rig_.spec().visemes, name);
  if (config == nullptr) throw Error(UnknownNameMessage("viseme", name, Keys(rig_.spec().visemes)));
  AddConfig(*config, weight, 0, "viseme " + std::string(name));
}

void ExpressionBuilder::AddParam(std::string_view name, float value) {
  const int index = rig_.FindParam(name);
  if (index < 0) {
    std::vector<std::string> names;
    for (const RigParam& param : rig_.params()) names.push_back(param.name);
    throw Error(UnknownNameMessage("rig parameter", name, names));
  }
  params_.values[index] += value;
}

std::vector<std::pair<int, float>> ResolveExpression(const Rig& rig, std::string_view name) {
  ExpressionBuilder builder(rig);
  if (name.starts_with("au:")) {
    builder.AddActionUnit(ParseActionUnit(name.substr(3), ""));
  } else if (name.starts_with("emotion:")) {
    builder.AddEmotion(EmotionFromString(name.substr(8)), 1.0f);
  } else if (name.starts_with("arkit:")) {
    builder.AddArkit(name.substr(6), 1.0f);
  } else if (name.starts_with("viseme:")) {
    builder.AddViseme(name.substr(7), 1.0f);
  } else if (rig.FindParam(name) >= 0) {
    builder.AddParam(name, 1.0f);
  } else {
    std::vector<std::string> names;
    for (const RigParam& param : rig.params()) names.push_back(param.name);
    for (const std::string& shape : ArkitBlendshapeNames()) names.push_back("arkit:" + shape);
    for (Emotion emotion : kEmotions) names.push_back(std::string("emotion:") + ToString(emotion));
    for (const std::string& viseme : VisemeNames()) names.push_back("viseme:" + viseme);
    throw Error(UnknownNameMessage("track", name, names) +
                " (tracks name a rig parameter, au:N, emotion:NAME, arkit:NAME or viseme:NAME)");
  }
  std::vector<std::pair<int, float>> out;
  for (size_t i = 0; i < builder.raw().values.size(); ++i) {
    if (builder.raw().values[i] != 0.0f)
      out.emplace_back(static_cast<int>(i), builder.raw().values[i]);
  }
  return out;
}

RigParams ExpressionBuilder::Finish() const {
  RigParams out = params_;
  for (size_t i = 0; i < out.values.size(); ++i) {
    out.values[i] = std::clamp(out.values[i], rig_.params()[i].min, rig_.params()[i].max);
  }
  return out;
}

}  // namespace facies
