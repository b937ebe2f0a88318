// anim: keys, tracks, layers and timelines; sampling them to (frames, params) arrays; the
// animation formats (read and write every one the build has).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>

#include "common.h"
#include "facies/anim/animation.h"
#include "facies/anim/animation_io.h"
#include "facies/anim/life.h"
#include "facies/anim/scene.h"
#include "facies/anim/timeline.h"
#include "facies/anim/timeline_io.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/anim/track.h"
#include "facies/core/limits.h"
#include "facies/rig/rig.h"
#if FACIES_WITH_SPEECH
#include "facies/speech/speech_formats.h"
#endif
#if FACIES_WITH_RENDER
#include "facies/render/animation_video.h"
#include "facies/render/renderer.h"
#endif
#include "python_types.h"

namespace facies::python {

namespace {

// A sampler with the lock its scratch buffers need (TimelineSampler::Sample is not
// thread-safe).
struct Sampler {
  Sampler(const Timeline& timeline, const Rig& rig) : sampler(timeline, rig) {}
  Sampler(const Timeline& timeline, ParamSpace space) : sampler(timeline, std::move(space)) {}
  TimelineSampler sampler;
  std::mutex mutex;
};

double CheckedFps(const Timeline& timeline, const py::object& fps) {
  const double rate = fps.is_none() ? timeline.fps : fps.cast<double>();
  CheckTiming(timeline.duration, rate, "fps");
  return rate;
}

py::array_t<float> SampleFrames(Sampler& s, double fps, const py::object& progress) {
  const int frames = s.sampler.NumFrames(fps);
  const size_t p = s.sampler.space().params.size();
  std::vector<float> out(static_cast<size_t>(frames) * p);
  const auto report = Callback<int, int>(progress);
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(s.mutex);
    RigParams params;
    for (int f = 0; f < frames; ++f) {
      s.sampler.Sample(static_cast<double>(f) / fps, &params);
      std::memcpy(out.data() + f * p, params.values.data(), p * sizeof(float));
      if (report && (f + 1) % 256 == 0) report(f + 1, frames);
    }
    if (report) report(frames, frames);
  }
  return Own<float>(std::move(out), {frames, static_cast<py::ssize_t>(p)});
}

std::vector<std::string> ParamNames(const ParamSpace& space) {
  std::vector<std::string> names;
  for (const RigParam& p : space.params) names.push_back(p.name);
  return names;
}

// The animation formats this build has: anim's, speech's (sound, mouth cues, spoken scenes)
// and the video (with a renderer made for it).
struct Formats {
  Formats() : formats(AnimationFormats::Builtin()) {
#if FACIES_WITH_SPEECH
    AddSpeechFormats(&formats);
#endif
  }
  AnimationFormats formats;
#if FACIES_WITH_RENDER
  std::unique_ptr<Renderer> renderer;
#endif
};

py::object FloatOrArray(const Track& track, const py::object& t) {
  if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t)) {
    return py::float_(track.Evaluate(t.cast<double>()));
  }
  auto times = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t);
  if (!times) throw Error("t: expected a time or an array of times (s)");
  std::vector<float> values(times.size());
  size_t segment = 0;
  for (py::ssize_t i = 0; i < times.size(); ++i) {
    values[i] = track.Evaluate(times.data()[i], &segment);
  }
  std::vector<py::ssize_t> shape(times.shape(), times.shape() + times.ndim());
  return Own<float>(std::move(values), shape);
}

}  // namespace

void BindAnim(py::module_& m) {
  py::class_<Key>(m, "Key", "A key of a track: time (s), value, and how the segment from it runs.")
      .def(py::init([](double time, float value, const std::string& interpolation,
                       float out_tangent, float in_tangent, const std::array<float, 4>& bezier) {
             Key key = MakeKey(time, value, KeyInterpolationFromString(interpolation));
             key.out_tangent = out_tangent;
             key.in_tangent = in_tangent;
             std::copy(bezier.begin(), bezier.end(), key.bezier);
             return key;
           }),
           py::arg("time"), py::arg("value"), py::arg("interpolation") = "linear",
           py::arg("out_tangent") = std::numeric_limits<float>::quiet_NaN(),
           py::arg("in_tangent") = std::numeric_limits<float>::quiet_NaN(),
           py::arg("bezier") = std::array<float, 4>{0.42f, 0.0f, 0.58f, 1.0f},
           "interpolation: 'step', 'linear', 'cubic' (Hermite; NaN tangents: Catmull-Rom) or "
           "'bezier' (a CSS cubic-bezier timing curve x1, y1, x2, y2). Tangents in value per "
           "second.")
      .def_readwrite("time", &Key::time)
      .def_readwrite("value", &Key::value)
      .def_property(
          "interpolation", [](const Key& k) { return std::string(ToString(k.interpolation)); },
          [](Key& k, const std::string& name) {
            k.interpolation = KeyInterpolationFromString(name);
          })
      .def_readwrite("out_tangent", &Key::out_tangent)
      .def_readwrite("in_tangent", &Key::in_tangent)
      .def("__eq__", [](const Key& a, const Key& b) { return a == b; })
      .def("__repr__", [](const Key& k) {
        return "<facies.Key t=" + std::to_string(k.time) + " v=" + std::to_string(k.value) + " " +
               ToString(k.interpolation) + ">";
      });

  py::class_<Track>(m, "Track",
                    "One named value over time: a rig parameter ('jaw_open'), 'au:12', "
                    "'emotion:happiness' or 'arkit:jawOpen', given by keys.")
      .def(py::init([](const std::string& name, const py::object& keys_or_times,
                       const py::object& values, const std::string& interpolation) {
             Track track{name, {}};
             if (values.is_none()) {
               if (!keys_or_times.is_none()) track.keys = keys_or_times.cast<std::vector<Key>>();
             } else {
               auto t = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
                   keys_or_times);
               const std::vector<float> v = ToFloats(values, "values");
               if (!t || t.ndim() != 1 || static_cast<size_t>(t.size()) != v.size()) {
                 throw Error("track '" + name + "': expected times and values of one length");
               }
               const KeyInterpolation mode = KeyInterpolationFromString(interpolation);
               track.keys.reserve(v.size());
               for (size_t i = 0; i < v.size(); ++i) {
                 track.keys.push_back(MakeKey(t.data()[i], v[i], mode));
               }
             }
             track.Validate("facies.Track");
             return track;
           }),
           py::arg("name"), py::arg("keys") = py::none(), py::arg("values") = py::none(),
           py::arg("interpolation") = "linear",
           "Track(name, [Key, ...]) or Track(name, times, values, interpolation='linear') from "
           "two (n,) arrays. Raises facies.Error for keys out of order or non-finite values.")
      .def_readwrite("name", &Track::name)
      .def_readwrite("keys", &Track::keys, "The keys (a copy; assign a list to change them).")
      .def_property_readonly(
          "times",
          [](const Track& t) {
            std::vector<double> times;
            for (const Key& k : t.keys) times.push_back(k.time);
            const py::ssize_t n = static_cast<py::ssize_t>(times.size());
            return Own<double>(std::move(times), {n});
          },
          "(n,) float64 key times, s.")
      .def_property_readonly(
          "values",
          [](const Track& t) {
            std::vector<float> values;
            for (const Key& k : t.keys) values.push_back(k.value);
            const py::ssize_t n = static_cast<py::ssize_t>(values.size());
            return Own<float>(std::move(values), {n});
          },
          "(n,) float32 key values.")
      .def("evaluate", &FloatOrArray, py::arg("t"),
           "The value at time t (s; a float or an array of times): the first key's before it, "
           "the last key's after it.")
      .def(
          "validate", [](const Track& t, const std::string& where) { t.Validate(where); },
          py::arg("where") = "track")
      .def("__eq__", [](const Track& a, const Track& b) { return a == b; })
      .def("__repr__", [](const Track& t) {
        return "<facies.Track '" + t.name + "': " + std::to_string(t.keys.size()) + " keys>";
      });

  py::class_<Layer>(m, "Layer",
                    "A layer of tracks: 'override', 'additive' or 'multiply' over the layers "
                    "below, by its weight (weight_keys scale it over time).")
      .def(py::init([](const std::string& name, const std::string& mode, float weight,
                       const std::vector<Track>& tracks, const std::vector<std::string>& groups,
                       const py::object& weight_keys) {
             Layer layer;
             layer.name = name;
             layer.mode = LayerModeFromString(mode);
             layer.weight = weight;
             layer.tracks = tracks;
             layer.groups = groups;
             if (!weight_keys.is_none()) layer.weight_keys = weight_keys.cast<Track>();
             return layer;
           }),
           py::arg("name") = "", py::arg("mode") = "additive", py::arg("weight") = 1.0f,
           py::arg("tracks") = std::vector<Track>{}, py::arg("groups") = std::vector<std::string>{},
           py::arg("weight_keys") = py::none())
      .def_readwrite("name", &Layer::name)
      .def_property(
          "mode", [](const Layer& l) { return std::string(ToString(l.mode)); },
          [](Layer& l, const std::string& mode) { l.mode = LayerModeFromString(mode); })
      .def_readwrite("weight", &Layer::weight)
      .def_readwrite("groups", &Layer::groups,
                     "Rig parameter groups it may touch (the rig file's); empty: all.")
      .def_readwrite("tracks", &Layer::tracks, "The tracks (a copy; assign a list).")
      .def_readwrite("weight_keys", &Layer::weight_keys)
      .def("__eq__", [](const Layer& a, const Layer& b) { return a == b; })
      .def("__repr__", [](const Layer& l) {
        return "<facies.Layer '" + l.name + "' " + ToString(l.mode) + ": " +
               std::to_string(l.tracks.size()) + " tracks>";
      });

  py::class_<Timeline>(m, "Timeline",
                       "The one animation type of facies: layers of tracks over [0, duration] "
                       "s; fps is the rate exports use unless told otherwise.")
      .def(py::init([](double duration, double fps, const std::vector<Layer>& layers) {
             Timeline timeline;
             timeline.duration = duration;
             timeline.fps = fps;
             timeline.layers = layers;
             timeline.Validate("facies.Timeline");
             return timeline;
           }),
           py::arg("duration") = 0.0, py::arg("fps") = 30.0,
           py::arg("layers") = std::vector<Layer>{})
      .def_readwrite("duration", &Timeline::duration, "Seconds.")
      .def_readwrite("fps", &Timeline::fps)
      .def_readwrite("layers", &Timeline::layers, "The layers, lowest first (a copy; assign).")
      .def(
          "validate", [](const Timeline& t, const std::string& where) { t.Validate(where); },
          py::arg("where") = "timeline",
          "Raises facies.Error naming the layer, track and key that is invalid.")
      .def("last_key_time", &Timeline::LastKeyTime)
      .def("to_json", &TimelineToJson, "facies timeline JSON (exact: every float kept).")
      .def_static("from_json", &TimelineFromJson, py::arg("text"),
                  py::arg("source") = "timeline.json")
      .def(
          "sample",
          [](const Timeline& timeline, const Rig& rig, const py::object& fps,
             const py::object& progress) {
            Sampler sampler(timeline, rig);
            return SampleFrames(sampler, CheckedFps(timeline, fps), progress);
          },
          py::arg("rig"), py::arg("fps") = py::none(), py::arg("progress") = py::none(),
          "(frames, P) float32 rig parameters at fps (the timeline's by default) from 0 to the "
          "duration inclusive (frame f at f / fps s). TimelineSampler for repeated sampling.")
      .def("__eq__", [](const Timeline& a, const Timeline& b) { return a == b; })
      .def("__repr__", [](const Timeline& t) {
        return "<facies.Timeline " + std::to_string(t.duration) + " s, " +
               std::to_string(t.layers.size()) + " layers>";
      });

  m.def("read_timeline", &ReadSceneOrTimeline, py::arg("path"),
        "A timeline or scene-script JSON file (by its first key). Raises facies.Error naming "
        "the file and field.");
  m.def("write_timeline", &WriteTimeline, py::arg("timeline"), py::arg("path"),
        "Writes facies timeline JSON, atomically.");
  m.def("read_arkit_csv", &ReadArkitCsv, py::arg("path"),
        "A Live Link Face CSV as one layer of 'arkit:<name>' tracks.");
  m.def("timeline_from_gltf", &TimelineFromGltf, py::arg("path"),
        "A glTF's first morph-weight animation as a timeline.");
  m.def(
      "life_layer",
      [](double duration, bool blinks, bool saccades, bool idle, uint64_t seed) {
        LifeOptions options;
        if (blinks) {
          options.blinks->seed = seed;
        } else {
          options.blinks.reset();
        }
        if (saccades) {
          options.saccades->seed = seed + 1;
        } else {
          options.saccades.reset();
        }
        if (idle) {
          options.idle->seed = seed + 2;
        } else {
          options.idle.reset();
        }
        CheckTime(duration, "duration");
        return MakeLifeLayer(duration, options);
      },
      py::arg("duration"), py::arg("blinks") = true, py::arg("saccades") = true,
      py::arg("idle") = true, py::arg("seed") = 1,
      "An additive 'life' layer over [0, duration] s: blinks (15-20 a minute), gaze saccades "
      "and an idle head sway, seeded (the same for a seed).");

  py::class_<Sampler>(m, "TimelineSampler",
                      "A timeline resolved against a rig once (every track to the parameters "
                      "it moves), then sampled without allocating. Keeps its own copy of the "
                      "timeline.")
      .def(py::init<const Timeline&, const Rig&>(), py::arg("timeline"), py::arg("rig"),
           "Raises facies.Error naming the layer and track (with close matches) for an "
           "unknown name.")
      .def_static(
          "arkit",
          [](const Timeline& timeline) {
            return std::make_unique<Sampler>(timeline, ParamSpace::Arkit());
          },
          py::arg("timeline"), "A sampler into ARKit's 52 weights ('arkit:<name>' tracks).")
      .def_property_readonly("param_names",
                             [](const Sampler& s) { return ParamNames(s.sampler.space()); })
      .def_property_readonly(
          "timeline", [](const Sampler& s) { return s.sampler.timeline(); }, "(a copy)")
      .def(
          "sample",
          [](Sampler& s, double t) {
            RigParams params;
            {
              std::lock_guard<std::mutex> lock(s.mutex);
              s.sampler.Sample(t, &params);
            }
            const py::ssize_t n = static_cast<py::ssize_t>(params.values.size());
            return Own<float>(std::move(params.values), {n});
          },
          py::arg("t"), "(P,) float32 values at time t (s), clamped to each range.")
      .def(
          "sample_frames",
          [](Sampler& s, const py::object& fps, const py::object& progress) {
            return SampleFrames(s, CheckedFps(s.sampler.timeline(), fps), progress);
          },
          py::arg("fps") = py::none(), py::arg("progress") = py::none(),
          "(frames, P) float32: frame f at f / fps s, from 0 to the duration inclusive (fps: "
          "the timeline's by default). Releases the GIL.")
      .def(
          "num_frames",
          [](const Sampler& s, const py::object& fps) {
            return s.sampler.NumFrames(CheckedFps(s.sampler.timeline(), fps));
          },
          py::arg("fps") = py::none())
      .def(
          "times",
          [](const Sampler& s, const py::object& fps) {
            const double rate = CheckedFps(s.sampler.timeline(), fps);
            std::vector<double> times(s.sampler.NumFrames(rate));
            for (size_t f = 0; f < times.size(); ++f) times[f] = static_cast<double>(f) / rate;
            const py::ssize_t n = static_cast<py::ssize_t>(times.size());
            return Own<double>(std::move(times), {n});
          },
          py::arg("fps") = py::none(), "(frames,) float64 times of sample_frames, s.");

  // The C++ side of bench/python/deform_bench.py: the median seconds of one
  // TimelineSampler::SampleFrames (a std::vector of RigParams, as C++ callers get it).
  m.def(
      "_time_sample_frames",
      [](const Timeline& timeline, const Rig& rig, double fps, int repeats) {
        const TimelineSampler sampler(timeline, rig);
        std::vector<double> seconds(std::max(repeats, 1));
        py::gil_scoped_release release;
        for (double& s : seconds) {
          const auto start = std::chrono::steady_clock::now();
          const std::vector<RigParams> frames = sampler.SampleFrames(fps);
          s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (frames.empty()) s = 0;
        }
        std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
        return seconds[seconds.size() / 2];
      },
      py::arg("timeline"), py::arg("rig"), py::arg("fps"), py::arg("repeats"),
      "Benchmark helper: the median seconds of one C++ SampleFrames over `repeats`.");

  py::class_<Animation>(m, "Animation",
                        "What the animation formats read and write: a timeline, its sound, and "
                        "for speech the phonemes and visemes behind it.")
      .def(py::init([](const Timeline& timeline, const py::object& sound) {
             Animation animation;
             animation.timeline = timeline;
             if (!sound.is_none()) animation.sound = sound.cast<Audio>();
             return animation;
           }),
           py::arg("timeline"), py::arg("sound") = py::none())
      .def_readwrite("timeline", &Animation::timeline, "(a copy; assign to change)")
      .def_readwrite("sound", &Animation::sound, "An Audio (empty when silent).")
      .def_property(
          "sound_file", [](const Animation& a) { return a.sound_file.string(); },
          [](Animation& a, const std::string& path) { a.sound_file = path; },
          "The recording the sound came from ('' for synthetic speech).")
      .def_property_readonly(
          "has_speech", [](const Animation& a) { return a.speech != nullptr; },
          "True when it carries speech timing (mouth cues can be written).");

  m.def(
      "animation_formats",
      [] {
        Formats f;
#if FACIES_WITH_RENDER
        AddVideoFormat(&f.formats, RenderOptions{}, nullptr);
#endif
        py::list out;
        for (const AnimationFormat& format : f.formats.all()) {
          py::dict d;
          d["names"] = format.names;
          d["extensions"] = format.extensions;
          d["motion"] = format.motion;
          d["key_states"] = format.key_states;
          d["sound"] = format.sound;
          d["readable"] = static_cast<bool>(format.read);
          out.append(d);
        }
        return out;
      },
      "Every animation format of this build: [{names, extensions, motion, key_states, sound, "
      "readable}].");
  m.def(
      "read_animation",
      [](const std::filesystem::path& path, const Rig& rig) {
        py::gil_scoped_release release;
        Formats f;
        return ReadAnimation(path, rig, f.formats);
      },
      py::arg("path"), py::arg("rig"),
      "Reads any animation a format reads, by extension: a timeline or scene (.json; a scene's "
      "'say' lines are spoken), a Live Link CSV, a glTF weight animation.");
  m.def(
      "write_animation",
      [](const Animation& animation, const Rig& rig, const std::filesystem::path& path,
         const std::string& format, double fps, const std::string& targets,
         bool extended_mouth_shapes, bool sound_beside, int width, int height,
         const py::object& progress) {
        AnimationWriteOptions options;
        options.format = format;
        options.fps = fps;
        options.targets = targets;
        options.extended_mouth_shapes = extended_mouth_shapes;
        options.sound_beside = sound_beside;
        options.progress = Callback<int, int>(progress);
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> stages = StageLock(rig);
        Formats f;
#if FACIES_WITH_RENDER
        RenderOptions video;
        video.width = width;
        video.height = height;
        video.Check();
        AddVideoFormat(&f.formats, video, nullptr);
        if (AnimationFormatFor(path, options, f.formats).name() == "mp4") {
          f.renderer = std::make_unique<Renderer>();
          AddVideoFormat(&f.formats, video, f.renderer.get());
        }
#else
        (void)width;
        (void)height;
#endif
        AnimationWriteSummary summary = WriteAnimation(animation, rig, path, options, f.formats);
        std::vector<std::string> files;
        for (const auto& file : summary.files) files.push_back(file.string());
        return std::make_pair(files, summary.description);
      },
      py::arg("animation"), py::arg("rig"), py::arg("path"), py::arg("format") = "",
      py::arg("fps") = 0.0, py::arg("targets") = "", py::arg("extended_mouth_shapes") = true,
      py::arg("sound_beside") = true, py::arg("width") = 512, py::arg("height") = 512,
      py::arg("progress") = py::none(),
      R"(Writes an animation in any format (animation_formats()): by `format` or the path's
extension (GLB / glTF, timeline JSON, ARKit CSV, PC2, OBJ sequence, WAV, Rhubarb TSV / JSON,
MP4 at width x height). fps: of sampled formats (0: the timeline's). targets: glTF morph
targets 'params', 'arkit' or 'baked'. progress(done, frames). Returns (files, description).
Releases the GIL.)");
}

}  // namespace facies::python
