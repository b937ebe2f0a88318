// The Timeline panel's calls: sampling an edited timeline into rig parameters for playback,
// opening and saving scene / timeline JSON in the project, and exporting through
// WriteAnimation with the CLI's table of formats (GLB, ARKit CSV, Rhubarb TSV, MP4, ...).
#pragma once

#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "facies/anim/animation.h"
#include "facies/rig/rig.h"
#include "studio/project_dir.h"

namespace facies::studio {

// A timeline in the page's form: the timeline JSON document of docs/formats.md. Throws
// facies::Error naming the field (TimelineFromJson's messages).
Timeline TimelineOfRequest(const nlohmann::json& document);

// {"timeline": {...}, "fps": 30} -> {"duration", "fps", "frame_count", "frames" (row by row)}.
nlohmann::json SampleTimeline(const nlohmann::json& request, const Rig& rig);
// The animation file's timeline (any format ReadAnimation reads: timeline or scene JSON, ARKit
// CSV, glTF) as the timeline JSON document, with "path".
nlohmann::json OpenTimeline(const ProjectDir& project, const std::string& path, const Rig& rig);
// {"path", "timeline", "overwrite"}: writes the timeline JSON (temporary file, then rename).
nlohmann::json SaveTimeline(const ProjectDir& project, const nlohmann::json& request);

// Progress of the export in flight, for the page's bar: frames done and in all (0, 0: none).
struct ExportProgress {
  std::atomic<int> done{0};
  std::atomic<int> total{0};
};
// {"path", "timeline", "format" (optional), "speech" (true: with the last line said, its sound
// and timing, for WAV, Rhubarb cues and a video with its voice), "overwrite"} -> {"files",
// "description"}. Every file the writer would make is checked to be in the project and new
// (unless overwrite) before any is written.
nlohmann::json ExportTimeline(const ProjectDir& project, const nlohmann::json& request,
                              const Rig& rig, std::shared_ptr<const Animation> spoken,
                              ExportProgress* progress);

}  // namespace facies::studio
