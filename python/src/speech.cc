// speech: Speak (text, a recording with its transcript, or a recording alone) -> audio,
// phonemes, visemes and a timeline; synthesis, voices, recognition, sound files.
#include <filesystem>

#include "common.h"
#include "facies/rig/rig.h"
#include "facies/speech/audio.h"
#include "facies/speech/recognizer.h"
#include "facies/speech/speak.h"
#include "facies/speech/synthesizer.h"
#include "facies/speech/visemes.h"
#include "python_types.h"

namespace facies::python {

namespace {

RecognizerMode ModeFromString(const std::string& name) {
  if (name == "words") return RecognizerMode::kWords;
  if (name == "phonetic") return RecognizerMode::kPhonetic;
  throw Error("recognizer '" + name + "': expected words or phonetic");
}

py::list Segments(const std::vector<RecognizedSegment>& segments) {
  py::list out;
  for (const RecognizedSegment& s : segments) {
    out.append(py::make_tuple(s.label, s.start, s.end, s.confidence));
  }
  return out;
}

py::dict RecognitionDict(const Recognition& r) {
  py::dict d;
  d["words"] = Segments(r.words);
  d["phones"] = Segments(r.phones);
  d["duration"] = r.duration;
  d["seconds"] = r.seconds;
  return d;
}

}  // namespace

void BindSpeech(py::module_& m) {
  py::class_<Phoneme>(m, "Phoneme", "A phoneme (or pause) in time.")
      .def_readonly("ipa", &Phoneme::ipa, "IPA as espeak-ng writes it ('oʊ'); '' for a pause.")
      .def_readonly("start", &Phoneme::start, "Seconds from the start of the audio.")
      .def_readonly("end", &Phoneme::end, "Seconds.")
      .def_readonly("word", &Phoneme::word, "Index into words, -1 for pauses.")
      .def_property_readonly("is_pause", &Phoneme::IsPause)
      .def("__repr__", [](const Phoneme& p) {
        return "<facies.Phoneme '" + p.ipa + "' " + std::to_string(p.start) + "-" +
               std::to_string(p.end) + " s>";
      });
  py::class_<Word>(m, "Word", "A word of the text and when it starts.")
      .def_readonly("text", &Word::text)
      .def_readonly("start", &Word::start, "Seconds.");
  py::class_<VisemeSegment>(m, "VisemeSegment",
                            "A viseme (one of the 15 Meta visemes) over an interval.")
      .def_property_readonly(
          "viseme", [](const VisemeSegment& s) { return std::string(ToString(s.viseme)); },
          "'sil', 'PP', 'FF', ... (viseme_names()).")
      .def_readonly("start", &VisemeSegment::start, "Seconds.")
      .def_readonly("end", &VisemeSegment::end, "Seconds.")
      .def_readonly("phoneme", &VisemeSegment::phoneme, "Index into the phonemes.")
      .def("__repr__", [](const VisemeSegment& s) {
        return std::string("<facies.VisemeSegment ") + ToString(s.viseme) + " " +
               std::to_string(s.start) + "-" + std::to_string(s.end) + " s>";
      });

  py::class_<Utterance>(m, "Utterance", "Speech: the sound and its phonemes and words in time.")
      .def_readonly("audio", &Utterance::audio, "The Audio (its samples a view, no copy).")
      .def_readonly("phonemes", &Utterance::phonemes, "[Phoneme], covering the audio (a copy).")
      .def_readonly("words", &Utterance::words, "[Word] (a copy).")
      .def_property_readonly("duration", &Utterance::Duration, "Seconds.");

  py::class_<SpokenAnimation>(
      m, "Speech",
      "What speak() gives: the utterance (audio, phonemes, words), its visemes, and the "
      "timeline of the rig's parameters (layers 'expression', 'life', 'speech'), "
      "coarticulated after Cohen and Massaro (1993).")
      .def_property_readonly(
          "audio", [](const SpokenAnimation& s) -> const Audio& { return s.utterance.audio; },
          py::return_value_policy::reference_internal, "The Audio (no copy).")
      .def_property_readonly(
          "samples",
          [](py::object self) {
            const Audio& audio = self.cast<const SpokenAnimation&>().utterance.audio;
            return View<float>(audio.samples.data(),
                               {static_cast<py::ssize_t>(audio.samples.size())}, self, false);
          },
          "(N,) float32 mono samples in [-1, 1], a read-only view (no copy).")
      .def_property_readonly(
          "sample_rate", [](const SpokenAnimation& s) { return s.utterance.audio.sample_rate; },
          "Hz (espeak-ng's 22,050, or the recording's).")
      .def_property_readonly(
          "duration", [](const SpokenAnimation& s) { return s.utterance.Duration(); }, "Seconds.")
      .def_readonly("utterance", &SpokenAnimation::utterance)
      .def_property_readonly(
          "phonemes", [](const SpokenAnimation& s) { return s.utterance.phonemes; },
          "[Phoneme] in time order (a copy).")
      .def_property_readonly(
          "words", [](const SpokenAnimation& s) { return s.utterance.words; }, "[Word].")
      .def_property_readonly(
          "visemes", [](const SpokenAnimation& s) { return s.visemes.segments; },
          "[VisemeSegment] in time order (a copy).")
      .def_property_readonly(
          "unknown_phonemes", [](const SpokenAnimation& s) { return s.visemes.unknown; },
          "Phonemes the viseme table does not know.")
      .def_readonly("timeline", &SpokenAnimation::timeline, "The Timeline of the rig's parameters.")
      .def_readonly("notes", &SpokenAnimation::notes,
                    "What to tell the user: how a recording aligned, warnings.")
      .def_property_readonly(
          "alignment",
          [](const SpokenAnimation& s) -> py::object {
            if (!s.alignment) return py::none();
            py::dict d;
            d["reference_duration"] = s.alignment->reference_duration;
            d["recording_duration"] = s.alignment->recording_duration;
            d["mean_cost"] = s.alignment->mean_cost;
            d["warnings"] = s.alignment->warnings;
            return d;
          },
          "With a recording and its transcript: the DTW alignment's summary dict; else None.")
      .def_property_readonly(
          "recognition",
          [](const SpokenAnimation& s) -> py::object {
            if (!s.recognition) return py::none();
            return RecognitionDict(*s.recognition);
          },
          "With a recording alone: {'words': [(label, start, end, confidence)], 'phones': "
          "[...], ...}; else None.")
      .def(
          "to_animation",
          [](const SpokenAnimation& s, const std::string& sound_file) {
            return s.ToAnimation(sound_file);
          },
          py::arg("sound_file") = "",
          "An Animation for write_animation(): the timeline, the sound and the speech timing "
          "(`sound_file`: the recording the sound came from, '' for synthetic speech).");

  m.def(
      "speak_with",
      [](const Rig& rig, const py::object& text, const py::object& recording,
         const std::string& voice, int rate, int pitch, bool ssml,
         const std::map<std::string, float>& emotions, bool life, double fps,
         const std::string& recognizer, const std::string& dialog, double min_word_confidence,
         const py::object& progress) {
        SpeakOptions options;
        options.synthesis.voice = voice;
        options.synthesis.rate = rate;
        options.synthesis.pitch = pitch;
        options.synthesis.ssml = ssml;
        for (const auto& [name, value] : emotions) options.emotions.emplace_back(name, value);
        if (!life) options.life = LifeOptions::Still();
        options.fps = fps;
        options.recognizer.mode = ModeFromString(recognizer);
        options.recognizer.dialog = dialog;
        options.min_word_confidence = min_word_confidence;
        options.recognizer.progress = Callback<double, double>(progress);
        const bool has_text = !text.is_none();
        const std::string words = has_text ? text.cast<std::string>() : std::string();
        const bool has_recording = !recording.is_none();
        const Audio sound = has_recording ? recording.cast<Audio>() : Audio{};
        if (!has_text && !has_recording) throw Error("speak: give a text, a recording or both");
        if (!dialog.empty() && (has_text || !has_recording))
          throw Error(
              "speak: dialog is an approximate transcript of a recording, in place of "
              "text (which is taken as exact)");
        py::gil_scoped_release release;
        if (!has_recording) return Speak(words, rig, options);
        if (!has_text) return Speak(sound, rig, options);
        return Speak(words, sound, rig, options);
      },
      py::arg("rig"), py::arg("text") = py::none(), py::arg("recording") = py::none(),
      py::arg("voice") = "en-us", py::arg("rate") = 175, py::arg("pitch") = 50,
      py::arg("ssml") = false, py::arg("emotions") = std::map<std::string, float>{},
      py::arg("life") = true, py::arg("fps") = 30.0, py::arg("recognizer") = "words",
      py::arg("dialog") = "", py::arg("min_word_confidence") = 0.0,
      py::arg("progress") = py::none(),
      R"(The speech pipeline as one call (speech::Speak) -> Speech.

text alone: synthesised by espeak-ng (voice 'en-us', 'de', 'en-us+f3'; rate 80..450 words per
  minute; pitch 0..100; ssml: the text is SSML, checked against an allow-list).
text and recording (an Audio): the transcript's synthetic phonemes aligned to the recording
  (DTW on MFCCs); the recording is the sound.
recording alone: its phones recognised (PocketSphinx, US English; recognizer 'words' or
  'phonetic'; progress(seconds done, seconds in all)); dialog: an approximate transcript that
  guides the word recogniser (it may be wrong); min_word_confidence 0..1: doubtful words move
  the jaw with the loudness instead of showing their phonemes.
emotions: {'happiness': 0.5} held under the speech; life: blinks, saccades, sway; fps: the
timeline's rate. Raises facies.Error for an unknown voice or emotion, text with nothing to
say. Releases the GIL. facies.speak() is the same with the default rig.)");

  m.def(
      "synthesize",
      [](const std::string& text, const std::string& voice, int rate, int pitch, bool ssml) {
        SynthesisOptions options;
        options.voice = voice;
        options.rate = rate;
        options.pitch = pitch;
        options.ssml = ssml;
        py::gil_scoped_release release;
        return Synthesize(text, options);
      },
      py::arg("text"), py::arg("voice") = "en-us", py::arg("rate") = 175, py::arg("pitch") = 50,
      py::arg("ssml") = false,
      "espeak-ng's audio (22,050 Hz) and timed IPA phonemes of a text (an Utterance).");
  m.def(
      "voices",
      [] {
        py::list out;
        for (const VoiceInfo& v : ListVoices()) {
          py::dict d;
          d["name"] = v.name;
          d["identifier"] = v.identifier;
          d["languages"] = v.languages;
          d["gender"] = v.gender == 1 ? "male" : v.gender == 2 ? "female" : "";
          out.append(d);
        }
        return out;
      },
      "The espeak-ng voices installed: [{name, identifier, languages, gender}].");
  m.def(
      "recognize",
      [](const Audio& recording, const std::string& mode, const py::object& progress) {
        RecognizerOptions options;
        options.mode = ModeFromString(mode);
        options.progress = Callback<double, double>(progress);
        py::gil_scoped_release release;
        Recognition r = Recognize(recording, options);
        py::gil_scoped_acquire gil;
        return RecognitionDict(r);
      },
      py::arg("recording"), py::arg("mode") = "words", py::arg("progress") = py::none(),
      "Speech recognition of a recording (PocketSphinx, US English): {'words': [(label, start "
      "s, end s, confidence)], 'phones': [...ARPAbet...], 'duration', 'seconds'}.");
  m.def(
      "read_audio",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return ReadAudio(path);
      },
      py::arg("path"), "Any sound file libsndfile reads (WAV, FLAC, OGG, AIFF), as mono Audio.");
  m.def("write_wav", &WriteWav, py::arg("audio"), py::arg("path"),
        "Writes 16-bit PCM WAV, atomically.");
  m.def("resample", &Resample, py::arg("audio"), py::arg("sample_rate"),
        "The audio at another rate (libsamplerate's sinc converter).");
  m.def(
      "phoneme_visemes",
      [](const std::string& ipa) {
        bool known = false;
        std::vector<std::pair<std::string, float>> parts;
        for (const VisemePart& p : VisemesOfPhoneme(ipa, &known)) {
          parts.emplace_back(ToString(p.viseme), p.fraction);
        }
        return std::make_pair(parts, known);
      },
      py::arg("ipa"), "([(viseme, fraction of the phoneme's time)], known) of one IPA phoneme.");
}

}  // namespace facies::python
