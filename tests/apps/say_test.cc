// facies say and voices as a user runs them: every output, the errors, batches, recordings,
// and the video's sound and mouth in sync.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "facies/speech/audio.h"
#include "facies/speech/synthesizer.h"
#include "facies/speech/visemes.h"
#include "support/cli.h"
#include "support/ffprobe.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::Facies;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(SayTest, WritesEveryFormat) {
  test::TempDir dir;
  auto run = Facies("say 'Hello, I am a talking face.' -o cues.tsv", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string tsv = test::ReadBytes(dir / "cues.tsv");
  EXPECT_THAT(tsv, StartsWith("0.00\tX\n"));
  EXPECT_THAT(tsv, HasSubstr("\tA\n"));  // the m of "am"
  run = Facies("say 'Hello.' --format rhubarb-json -o cues.json", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(test::ReadBytes(dir / "cues.json"), HasSubstr("\"mouthCues\""));
  run = Facies("say 'Hello, how are you?' --emotion happiness=0.5 -o line.json", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string timeline = test::ReadBytes(dir / "line.json");
  EXPECT_THAT(timeline, HasSubstr("emotion:happiness"));
  EXPECT_THAT(timeline, HasSubstr("\"speech\""));
  // The timeline plays back through the other verbs.
  run = Facies("animate line.json -o line.pc2", dir);
  EXPECT_EQ(run.code, 0) << run.err;
  run = Facies("say 'Hello.' -o line.glb", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "line.glb"));
  EXPECT_TRUE(std::filesystem::exists(dir / "line.wav"));
  EXPECT_THAT(run.out, HasSubstr("52 ARKit morph targets"));
  run = Facies("say 'Hello.' -o line.csv", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(test::ReadBytes(dir / "line.csv"),
              StartsWith("Timecode,BlendShapeCount,EyeBlinkLeft"));
  run = Facies("say 'Hello.' -o voice.wav", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  // Decoded by libsndfile, as any player would.
  for (const char* wav : {"voice.wav", "line.wav"}) {
    const Audio voice = ReadAudio(dir / wav);
    EXPECT_EQ(voice.sample_rate, 22050) << wav;
    EXPECT_GT(voice.Duration(), 0.3) << wav;
  }
  run = Facies("voices", dir);
  EXPECT_EQ(run.code, 0);
  EXPECT_THAT(run.out, HasSubstr("en-us"));
}

TEST(SayTest, BadInputIsAClearErrorAndWritesNothing) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"say '' -o x.tsv", "nothing to say"},
      {"say '?! ...' -o x.tsv", "only punctuation, symbols or emoji"},
      {"say '😀🎉' -o x.tsv", "only punctuation, symbols or emoji"},
      {"say hi --voice en-uss -o x.tsv", "did you mean 'en-us'"},
      {"say --audio nothing.wav -o x.tsv", "nothing.wav"},
      {"say --audio notes.txt --text hi -o x.tsv", "notes.txt: not an audio file"},
      {"say hi -o x.avi", "unknown animation format '.avi'"},
      {"say hi -o missing/x.tsv", "the folder 'missing' does not exist"},
      {"say hi --text hi -o x.tsv", "give the text once"},
  };
  test::WriteText(dir / "notes.txt", "not audio\n");
  for (const auto& [args, message] : cases) {
    const auto run = Facies(args, dir);
    EXPECT_EQ(run.code, 1) << args;
    EXPECT_THAT(run.err, HasSubstr(message)) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.tsv"));
  // A transcript far longer than the recording.
  ASSERT_EQ(Facies("say 'Hi.' -o short.wav", dir).code, 0);
  const auto run = Facies(
      "say --audio short.wav --text 'This transcript goes on and on, far longer than the "
      "short recording it claims to be the transcript of.' -o x.tsv",
      dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("is it the recording's transcript?"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.tsv"));
}

TEST(SayTest, ARecordingWithItsTranscript) {
  test::TempDir dir;
  ASSERT_EQ(
      Facies("say 'Good morning, everyone.' --voice en-us+f3 --rate 150 -o rec.wav", dir).code, 0);
  const auto run = Facies("say --audio rec.wav --text 'Good morning, everyone.' -o cues.tsv", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("aligned the transcript"));
  EXPECT_THAT(test::ReadBytes(dir / "cues.tsv"), HasSubstr("\tA\n"));  // the m of "morning"
}

TEST(SayTest, ARecordingAloneIsRecognised) {
  test::TempDir dir;
  ASSERT_EQ(
      Facies("say 'Good morning, everyone.' --voice en-us+f2 --rate 150 -o rec.wav", dir).code, 0);
  for (const char* mode : {"words", "phonetic"}) {
    const auto run =
        Facies(std::string("say --audio rec.wav --recognizer ") + mode + " -o cues.tsv", dir);
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_THAT(run.err, HasSubstr("recognised")) << mode;
    const std::string cues = test::ReadBytes(dir / "cues.tsv");
    EXPECT_THAT(cues, HasSubstr("\tX\n")) << mode;  // the silence before and after
    EXPECT_GT(std::count(cues.begin(), cues.end(), '\n'), 4) << mode << cues;
  }
}

TEST(SayTest, ADialogHintAndTheRecognisersConfidence) {
  test::TempDir dir;
  ASSERT_EQ(Facies("say 'My brother bought a new car last month.' --voice en-us+f2 --rate 150 "
                   "-o rec.wav",
                   dir)
                .code,
            0);
  // The dialog is approximate ("week" is wrong): it guides the recogniser, it is not timed.
  auto run = Facies(
      "say --audio rec.wav --dialog 'My brother bought a new car last week.' "
      "-o hint.json",
      dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("recognised"));
  const nlohmann::json json = nlohmann::json::parse(test::ReadBytes(dir / "hint.json"));
  const nlohmann::json& heard = json.at("speech").at("recognized");
  ASSERT_GT(heard.size(), 4u);
  std::string words;
  for (const nlohmann::json& w : heard) {
    EXPECT_GE(w.at("confidence").get<double>(), 0.0);
    EXPECT_LE(w.at("confidence").get<double>(), 1.0);
    if (w.at("label") != "SIL") words += w.at("label").get<std::string>() + " ";
  }
  EXPECT_THAT(words, HasSubstr("brother bought a new car")) << words;
  EXPECT_FALSE(json.at("speech").at("phonemes").empty());
  // Typographic punctuation separates words; a typographic apostrophe is an apostrophe.
  run = Facies(
      "say --audio rec.wav --dialog '“My brother—he bought a new car… last month.”' "
      "-o curly.tsv",
      dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.err, Not(HasSubstr("not in the recogniser's dictionary"))) << run.err;
  // The timeline reads back (its "speech" member is the reader's to ignore).
  EXPECT_EQ(Facies("animate hint.json -o hint.pc2", dir).code, 0);
  // Doubtful words move the jaw only: fewer cues than with every word's phonemes.
  run = Facies("say --audio rec.wav -o all.tsv", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  run = Facies("say --audio rec.wav --min-confidence 0.99 -o doubtful.tsv", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string all = test::ReadBytes(dir / "all.tsv");
  const std::string doubtful = test::ReadBytes(dir / "doubtful.tsv");
  EXPECT_LT(std::count(doubtful.begin(), doubtful.end(), '\n'),
            std::count(all.begin(), all.end(), '\n'));
  EXPECT_EQ(doubtful.find("\tA\n"), std::string::npos) << doubtful;  // no closure guessed
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"say hi --dialog 'hi' -o x.tsv", "--dialog: an approximate transcript of --audio"},
           {"say --audio rec.wav --text hi --dialog hi -o x.tsv", "in place of --text"},
           {"say --audio rec.wav --recognizer phonetic --dialog hi -o x.tsv", "phonetic"},
           {"say --audio rec.wav --dialog 'zzqx qqzx' -o x.tsv", "knows (zzqx, qqzx)"},
           {"say --hints --audio rec.wav -o x.tsv", "--hints: takes a --batch table"},
           {"say --audio rec.wav --min-confidence 2 -o x.tsv", "--min-confidence"},
           {"say hi --min-confidence 0.2 -o x.tsv", "a text is taken as exact"},
           {"say hi --audio rec.wav --min-confidence 0.2 -o x.tsv", "a text is taken as exact"},
       }) {
    run = Facies(args, dir);
    EXPECT_NE(run.code, 0) << args;  // 1, or 2 for a usage error
    EXPECT_THAT(run.err, HasSubstr(message)) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.tsv"));
}

// A 16-bit stereo WAV of the sound, the right channel at half the left's level.
void WriteStereoWav(const Audio& audio, const std::filesystem::path& path) {
  std::string bytes = "RIFF----WAVEfmt ";
  auto put = [&](uint32_t value, int size) {
    for (int i = 0; i < size; ++i) bytes += static_cast<char>((value >> (8 * i)) & 0xFF);
  };
  put(16, 4), put(1, 2), put(2, 2), put(audio.sample_rate, 4), put(audio.sample_rate * 4, 4);
  put(4, 2), put(16, 2);
  bytes += "data";
  put(static_cast<uint32_t>(audio.samples.size() * 4), 4);
  for (float s : audio.samples) {
    put(static_cast<uint16_t>(static_cast<int16_t>(std::lround(s * 32000.0f))), 2);
    put(static_cast<uint16_t>(static_cast<int16_t>(std::lround(s * 16000.0f))), 2);
  }
  const uint32_t riff = static_cast<uint32_t>(bytes.size() - 8);
  for (int i = 0; i < 4; ++i) bytes[4 + i] = static_cast<char>((riff >> (8 * i)) & 0xFF);
  test::WriteText(path, bytes);
}

TEST(SayTest, RecordingsOfEveryKindAloneAreLipSyncedOrClearlyRefused) {
  test::TempDir dir;
  ASSERT_EQ(
      Facies("say 'Good morning, everyone.' --voice en-us+f2 --rate 150 -o rec.wav", dir).code, 0);
  const Audio voice = ReadAudio(dir / "rec.wav");
  // Telephone audio and a stereo 48 kHz studio file: recognised as the original.
  WriteWav(Resample(voice, 8000), dir / "telephone.wav");
  WriteStereoWav(Resample(voice, 48000), dir / "studio.wav");
  Audio silence;
  silence.sample_rate = 16000;
  silence.samples.assign(3 * 16000, 0.0f);
  WriteWav(silence, dir / "silence.wav");
  for (const char* file : {"telephone.wav", "studio.wav"}) {
    const auto run = Facies(std::string("say --audio ") + file + " -o cues.tsv", dir);
    ASSERT_EQ(run.code, 0) << file << run.err;
    const std::string cues = test::ReadBytes(dir / "cues.tsv");
    EXPECT_THAT(cues, HasSubstr("\tA\n")) << file << cues;  // the m of "morning"
  }
  // Silence only: the mouth at rest throughout.
  auto run = Facies("say --audio silence.wav -o cues.tsv", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(test::ReadBytes(dir / "cues.tsv"), "0.00\tX\n3.00\tX\n");
  // A 0-byte file and a WAV without samples.
  test::WriteText(dir / "empty.wav", "");
  Audio none;
  none.sample_rate = 16000;
  WriteWav(none, dir / "none.wav");
  for (const auto& [file, message] : {std::pair{"empty.wav", "empty.wav: not an audio file"},
                                      std::pair{"none.wav", "none.wav: the audio file is empty"}}) {
    run = Facies(std::string("say --audio ") + file + " -o x.tsv", dir);
    EXPECT_EQ(run.code, 1) << file;
    EXPECT_THAT(run.err, HasSubstr(message)) << file;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.tsv"));
}

TEST(SayTest, BatchLinesWithRecordingsAndWithout) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "takes");
  ASSERT_EQ(
      Facies("say 'Please call me back.' --voice en-us+f2 --rate 150 -o takes/call.wav", dir).code,
      0);
  ASSERT_EQ(Facies("say 'Good morning.' --voice en-us+f3 --rate 150 -o takes/hello.wav", dir).code,
            0);
  test::WriteText(dir / "takes" / "lines.tsv",
                  "# id\ttext\trecording\nsynthetic\tHello there.\n"
                  "hello\tGood morning.\thello.wav\ncall\t\tcall.wav\n");
  std::filesystem::create_directory(dir / "out");
  auto run = Facies("say --batch takes/lines.tsv --format json -o out", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("wrote 3 of 3 lines"));
  const auto speech = [&](const char* id) {
    return nlohmann::json::parse(test::ReadBytes(dir / "out" / (std::string(id) + ".json")))
        .at("speech");
  };
  EXPECT_FALSE(speech("synthetic").contains("recognized"));
  EXPECT_FALSE(speech("hello").contains("recognized"));  // timed by its transcript
  EXPECT_TRUE(speech("call").contains("recognized"));
  // With --hints a line's text is its recording's dialog: its words the recogniser does not
  // know are noted with the line's id, as a single recording's are.
  test::WriteText(dir / "takes" / "hinted.tsv", "hello\tGood morning zzqx.\thello.wav\n");
  std::filesystem::create_directory(dir / "hinted");
  run = Facies("say --batch takes/hinted.tsv --hints --format tsv -o hinted", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("note: hello: ")) << run.err;
  EXPECT_THAT(run.err, HasSubstr("zzqx")) << run.err;
  // A batch never writes over the recordings it reads (the lines' sounds into their folder).
  const std::string before = test::ReadBytes(dir / "takes" / "hello.wav");
  run = Facies("say --batch takes/lines.tsv --format wav -o takes", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("a recording the table names"));
  EXPECT_EQ(test::ReadBytes(dir / "takes" / "hello.wav"), before);
  EXPECT_FALSE(std::filesystem::exists(dir / "takes" / "synthetic.wav"));
  test::WriteText(dir / "bad.tsv", "a\t\n");
  run = Facies("say --batch bad.tsv --format tsv -o out", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("bad.tsv:1: no text"));
}

TEST(SayTest, BatchDoesEveryLineOnceAndSkipsWhatIsDone) {
  test::TempDir dir;
  test::WriteText(dir / "lines.tsv",
                  "# id\ttext\nguard_01\tHalt! Who goes there?\nguard_02\tMove along.\n"
                  "merchant_01\tFine wares for sale!\n");
  // The output folder must exist (docs/cli.md): a missing one is an error, not created.
  auto run = Facies("say --batch lines.tsv --format tsv -o dialogue", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("the output folder 'dialogue' does not exist"));
  test::WriteText(dir / "not_a_folder.obj", "");
  run = Facies("say --batch lines.tsv --format tsv -o not_a_folder.obj", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("is not a folder"));
  std::filesystem::create_directory(dir / "dialogue");
  run = Facies("say --batch lines.tsv --format tsv -o dialogue", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  for (const char* id : {"guard_01", "guard_02", "merchant_01"})
    EXPECT_TRUE(std::filesystem::exists(dir / "dialogue" / (std::string(id) + ".tsv"))) << id;
  EXPECT_THAT(run.out, HasSubstr("wrote 3 of 3 lines"));
  run = Facies("say --batch lines.tsv --format tsv -o dialogue", dir);
  EXPECT_THAT(run.out, HasSubstr("3 already there"));
  test::WriteText(dir / "bad.tsv", "ok_1\tFine.\nno tab here\n");
  run = Facies("say --batch bad.tsv --format tsv -o out2", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("bad.tsv:2: expected id<TAB>text"));
}

TEST(SayTest, BatchVideosRunConcurrentlyWithErrorsInTableOrder) {
  test::TempDir dir;
  // Two good lines and two whose recordings are missing, at once on two workers.
  test::WriteText(dir / "lines.tsv",
                  "one\tHello there.\nlost_b\t\tmissing_b.wav\ntwo\tGood morning.\n"
                  "lost_d\t\tmissing_d.wav\n");
  std::filesystem::create_directory(dir / "out");
  const auto run = Facies("say --batch lines.tsv --size 96x64 -j 2 -o out", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.out,
              HasSubstr("wrote 2 of 4 lines into out (0 already there, 2 failed; 2 jobs)"));
  const size_t b = run.err.find("error: lost_b: "), d = run.err.find("error: lost_d: ");
  ASSERT_NE(b, std::string::npos) << run.err;
  ASSERT_NE(d, std::string::npos) << run.err;
  EXPECT_LT(b, d) << "the failures in the table's order, however the workers finished";
  EXPECT_THAT(run.err, HasSubstr("missing_b.wav"));
  for (const char* id : {"one", "two"}) {
    const std::filesystem::path video = dir / "out" / (std::string(id) + ".mp4");
    EXPECT_GT(test::StreamDuration(video, "v:0"), 0.5) << id;
    EXPECT_GT(test::StreamDuration(video, "a:0"), 0.5) << id;
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir / "out"))
    EXPECT_EQ(entry.path().extension(), ".mp4") << "no temporary file left: " << entry.path();
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir / "out"), {}), 2);
}

TEST(SayTest, ScenesSpeakTheirLines) {
  test::TempDir dir;
  test::WriteText(dir / "scene.json", R"({"facies_scene": 1, "duration": 2, "fps": 30,
    "emotions": [{"emotion": "happiness", "start": 0, "end": 6, "intensity": 0.6}],
    "keys": {"jaw_open": [[0.0, 0.0], [0.2, 0.5], [0.4, 0.0]]},
    "say": [{"text": "Hello there.", "start": 0.5},
            {"text": "Nice to meet you.", "start": 2.5, "voice": "en-us+f3", "rate": 160}]})");
  auto run = Facies("animate scene.json -o scene.json.out.json", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "scene.json.out.wav"));
  const std::string timeline = test::ReadBytes(dir / "scene.json.out.json");
  EXPECT_THAT(timeline, HasSubstr("\"speech\""));
  EXPECT_THAT(timeline, HasSubstr("\"weight_keys\""));
  run = Facies("render scene.json --size 96x96 -o scene.mp4", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("with sound"));
  // Lines that overlap are refused, naming them.
  test::WriteText(dir / "overlap.json", R"({"facies_scene": 1, "duration": 2,
    "say": [{"text": "One two three four five.", "start": 0}, {"text": "Six.", "start": 0.5}]})");
  run = Facies("animate overlap.json -o o.json", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("say[1]: starts at 0.50 s, before say[0] ends"));
  test::WriteText(dir / "typo.json", R"({"facies_scene": 1, "duration": 2,
    "say": [{"text": "Hi.", "start": 0, "voice": "en-uss"}]})");
  run = Facies("animate typo.json -o t.json", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("say[0]: unknown voice 'en-uss'"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.json"));
}

// Reads raw little-endian 16-bit mono samples.
std::vector<float> ReadPcm(const std::filesystem::path& path) {
  const std::string bytes = test::ReadBytes(path);
  std::vector<float> out(bytes.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) {
    const auto lo = static_cast<uint8_t>(bytes[2 * i]), hi = static_cast<uint8_t>(bytes[2 * i + 1]);
    out[i] = static_cast<int16_t>(lo | (hi << 8)) / 32768.0f;
  }
  return out;
}

TEST(SayTest, TheVideosSoundAndMouthAgree) {
  test::TempDir dir;
  const std::string text = "Mama, bob, papa.";
  const int width = 160, height = 120;
  constexpr double kFps = 30.0;
  auto run = Facies("say '" + text + "' --still --camera mouth --size 160x120 -o v.mp4", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  ASSERT_EQ(test::Shell("ffmpeg -loglevel error -i v.mp4 -f s16le -ac 1 -ar 22050 a.raw && "
                        "ffmpeg -loglevel error -i v.mp4 -f rawvideo -pix_fmt gray g.raw",
                        dir),
            0);
  // What espeak-ng said, and when (the same synthesis the command ran).
  const Utterance u = Synthesize(text);
  const VisemeSequence visemes = ToVisemes(u.phonemes);

  // The sound: where the decoded track matches the synthesis (cross-correlation, +-100 ms).
  const std::vector<float> decoded = ReadPcm(dir / "a.raw");
  ASSERT_GT(decoded.size(), u.audio.samples.size() * 9 / 10);
  int best_lag = 0;
  double best = -1e30;
  for (int lag = -2205; lag <= 2205; lag += 11) {
    double sum = 0.0;
    for (size_t i = 0; i < u.audio.samples.size(); i += 3) {
      const long j = static_cast<long>(i) + lag;
      if (j >= 0 && j < static_cast<long>(decoded.size())) sum += u.audio.samples[i] * decoded[j];
    }
    if (sum > best) best = sum, best_lag = lag;
  }
  const double audio_offset = best_lag / 22050.0;
  EXPECT_LT(std::abs(audio_offset), 0.010);

  // The picture: how many pixels of each frame turn dark where the closed mouth of the first
  // frame is not (the mouth's interior showing, not the shading of pressed or pursed lips).
  const std::string pixels = test::ReadBytes(dir / "g.raw");
  const size_t frame_size = static_cast<size_t>(width) * height;
  const size_t frames = pixels.size() / frame_size;
  ASSERT_NEAR(frames / kFps, u.Duration(), 2.0 / kFps);
  std::vector<double> openness(frames, 0.0);
  for (size_t f = 0; f < frames; ++f) {
    for (size_t p = 0; p < frame_size; ++p) {
      openness[f] += static_cast<uint8_t>(pixels[f * frame_size + p]) < 70 &&
                     static_cast<uint8_t>(pixels[p]) >= 70;
    }
  }
  const double widest = *std::max_element(openness.begin(), openness.end());
  int checked = 0;
  for (const VisemeSegment& s : visemes.segments) {
    if (s.viseme != Viseme::kPP) continue;
    // The closure: the run of closed frames (open by under a tenth of the widest) nearest to
    // the bilabial's centre. A bilabial between vowels closes briefly, so the run's middle
    // is the moment of closure; at the edge of a pause the lips stay closed, and the run must
    // reach the bilabial.
    const double expected = s.Centre() + audio_offset;
    const double closed = 0.1 * widest;
    long nearest = -1;
    for (size_t f = 0; f < frames; ++f) {
      if (openness[f] <= closed &&
          (nearest < 0 || std::abs(f / kFps - expected) < std::abs(nearest / kFps - expected)))
        nearest = static_cast<long>(f);
    }
    ASSERT_GE(nearest, 0) << "the lips never close near " << expected;
    long first = nearest, last = nearest;
    while (first > 0 && openness[first - 1] <= closed) --first;
    while (last + 1 < static_cast<long>(frames) && openness[last + 1] <= closed) ++last;
    const double from = first / kFps, to = last / kFps;
    const bool brief = to + 1 / kFps - from < 0.2;  // frames first..last show for this long
    const double error = brief ? std::abs(0.5 * (from + to) - expected)
                               : std::max({0.0, from - expected, expected - to});
    EXPECT_LT(error, 0.045) << "bilabial at " << expected << " s, lips closed " << from << ".."
                            << to << " s";
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

}  // namespace
}  // namespace facies
