#include "studio/studio_timeline.h"

#include <cmath>

#include "commands/animation_output.h"
#include "facies/anim/animation_io.h"
#include "facies/anim/timeline_io.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/core/error.h"
#include "studio/http_error.h"

namespace facies::studio {

namespace {

bool BoolOr(const nlohmann::json& request, const char* field, bool fallback) {
  if (!request.contains(field)) return fallback;
  if (!request[field].is_boolean()) throw Error(std::string(field) + ": expected true or false");
  return request[field].get<bool>();
}

std::string PathOf(const nlohmann::json& request) {
  if (!request.is_object() || !request.contains("path") || !request["path"].is_string()) {
    throw Error("path: expected a file name in the project");
  }
  return request["path"].get<std::string>();
}

nlohmann::json FramesJson(const TimelineSampler& sampler, double fps) {
  const std::vector<RigParams> frames = sampler.SampleFrames(fps);
  nlohmann::json values = nlohmann::json::array();
  for (const RigParams& frame : frames) {
    for (float v : frame.values) values.push_back(std::round(v * 1e4f) / 1e4f);
  }
  return {{"duration", sampler.timeline().duration},
          {"fps", fps},
          {"frame_count", frames.size()},
          {"frames", values}};
}

}  // namespace

Timeline TimelineOfRequest(const nlohmann::json& document) {
  if (!document.is_object()) throw Error("timeline: expected a timeline JSON object");
  Timeline timeline = TimelineFromJson(document.dump(), "timeline");
  timeline.Validate("timeline");
  return timeline;
}

nlohmann::json SampleTimeline(const nlohmann::json& request, const Rig& rig) {
  if (!request.is_object() || !request.contains("timeline")) {
    throw Error("sample: expected {\"timeline\": ..., \"fps\": ...}");
  }
  const Timeline timeline = TimelineOfRequest(request["timeline"]);
  double fps = timeline.fps;
  if (request.contains("fps")) {
    if (!request["fps"].is_number()) throw Error("sample.fps: expected a number");
    fps = request["fps"].get<double>();
  }
  CheckTiming(timeline.duration, fps, "sample");
  return FramesJson(TimelineSampler(timeline, rig), fps);
}

nlohmann::json OpenTimeline(const ProjectDir& project, const std::string& path, const Rig& rig) {
  const std::filesystem::path file = project.Existing(path);
  const Animation animation = ReadAnimation(file, rig, cli::CliAnimationFormats());
  nlohmann::json document = nlohmann::json::parse(TimelineToJson(animation.timeline));
  return {{"path", project.Relative(file)}, {"timeline", document}};
}

nlohmann::json SaveTimeline(const ProjectDir& project, const nlohmann::json& request) {
  const std::string path = PathOf(request);
  if (std::filesystem::path(path).extension() != ".json") {
    throw Error("path '" + path + "': a timeline is saved as .json");
  }
  if (!request.contains("timeline")) throw Error("timeline: missing");
  const Timeline timeline = TimelineOfRequest(request["timeline"]);
  const std::filesystem::path file = project.Create(path, BoolOr(request, "overwrite", false));
  WriteTimeline(timeline, file);  // a temporary file in the same folder, then a rename
  return {{"path", project.Relative(file)}, {"written", true}};
}

nlohmann::json ExportTimeline(const ProjectDir& project, const nlohmann::json& request,
                              const Rig& rig, std::shared_ptr<const Animation> spoken,
                              ExportProgress* progress) {
  const std::string path = PathOf(request);
  if (!request.contains("timeline")) throw Error("timeline: missing");
  Animation animation;
  if (BoolOr(request, "speech", false)) {
    if (!spoken) throw Error("speech: nothing was said yet (say a line in the Say panel first)");
    animation = *spoken;
  }
  animation.timeline = TimelineOfRequest(request["timeline"]);
  AnimationWriteOptions options;
  if (request.contains("format")) {
    if (!request["format"].is_string()) throw Error("format: expected a format name");
    options.format = request["format"].get<std::string>();
  }
  options.progress = [progress](int done, int total) {
    progress->done = done;
    progress->total = total;
  };
  const bool overwrite = BoolOr(request, "overwrite", false);
  const std::filesystem::path first = project.Resolve(path);
  // A renderer (a GL context) only for a video.
  std::unique_ptr<Renderer> renderer;
  if (AnimationFormatFor(first, options, cli::CliAnimationFormats()).name() == "mp4") {
    renderer = std::make_unique<Renderer>(RenderBackend::kAuto);
  }
  RenderOptions video;
  video.width = 640;
  video.height = 640;
  const AnimationFormats formats = cli::CliAnimationFormats(video, renderer.get());
  // Every file it would write (an OBJ sequence's frames, the WAV beside) in the project and new;
  // a file outside the project is named with '..' here and refused.
  for (const std::filesystem::path& file :
       AnimationOutputs(animation, rig, first, options, formats)) {
    project.Create(project.Relative(file), overwrite);
  }
  const AnimationWriteSummary summary = WriteAnimation(animation, rig, first, options, formats);
  progress->done = 0;
  progress->total = 0;
  nlohmann::json files = nlohmann::json::array();
  for (const std::filesystem::path& file : summary.files) files.push_back(project.Relative(file));
  return {{"files", files}, {"description", summary.description}};
}

}  // namespace facies::studio
