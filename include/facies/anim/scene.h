// Scene scripts: a JSON file of keys, emotions over time and procedural life, turned into a
// timeline (docs/formats.md, "Scene scripts"). Speech segments come with the speech module.
#pragma once

#include <filesystem>
#include <string_view>

#include "facies/anim/timeline.h"

namespace facies {

inline constexpr int kSceneVersion = 1;

// Throws facies::Error naming the file and field.
Timeline SceneFromJson(std::string_view text, std::string_view source);
Timeline ReadScene(const std::filesystem::path& path);

// A scene file or a timeline file, by its first key ("facies_scene" or "facies_timeline").
Timeline ReadSceneOrTimeline(const std::filesystem::path& path);
// The folder an animation's relative paths (key-state meshes) start from.
std::filesystem::path AnimationFolder(const std::filesystem::path& path);

}  // namespace facies
