// SSML is checked before espeak-ng reads it: only elements that shape speech pass, and nothing
// in user text can make espeak-ng open a file or start a command.
#include "facies/speech/ssml.h"

#include <espeak-ng/speak_lib.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "facies/core/error.h"
#include "facies/speech/synthesizer.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

std::string Refusal(const std::string& ssml) {
  try {
    CheckSsml(ssml, "--ssml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SsmlTest, ElementsThatShapeSpeechPass) {
  EXPECT_EQ(Refusal(R"(<?xml version="1.0"?><speak version="1.1" xml:lang="en-US"><p><s>Hi )"
                    R"(<emphasis level="strong">there</emphasis>.</s></p><break time="300ms"/>)"
                    R"(<prosody rate="slow" pitch="+10%">Slowly &amp; gently &#x263A;.</prosody>)"
                    R"(<say-as interpret-as="characters">SSML</say-as><sub alias="web">WWW</sub>)"
                    R"(<mark name="m1"/><voice gender="female" variant="2">Bye.</voice></speak>)"),
            "");
  EXPECT_EQ(Refusal("No tags at all, 3 > 2."), "");
}

TEST(SsmlTest, WhatReadsFilesOrIsNotSsmlIsRefusedSayingWhere) {
  EXPECT_THAT(Refusal(R"(<speak><audio src="/dev/zero"/>Hi.</speak>)"),
              HasSubstr("--ssml: SSML at character 8: element <audio> is not accepted (it reads "
                        "a file)"));
  EXPECT_THAT(Refusal(R"(<speak xml:base="/etc/">Hi.</speak>)"),
              HasSubstr("attribute 'xml:base' is not accepted on <speak>"));
  EXPECT_THAT(Refusal(R"(<!DOCTYPE speak [<!ENTITY x SYSTEM "/etc/passwd">]><speak>&x;</speak>)"),
              HasSubstr("DOCTYPE"));
  EXPECT_THAT(Refusal("<speak>&x;</speak>"), HasSubstr("entity '&x;' is not accepted"));
  EXPECT_THAT(Refusal(R"(<speak><voice name="../../etc/passwd">Hi</voice></speak>)"),
              HasSubstr("a voice name may not hold '/'"));
  EXPECT_THAT(Refusal("<speak><p>Hi.</speak>"), HasSubstr("</speak> closes <p>"));
  EXPECT_THAT(Refusal("<speak>Hi."), HasSubstr("<speak> is not closed"));
  EXPECT_THAT(Refusal("<speak><?php x ?></speak>"), HasSubstr("processing instructions"));
  std::string deep;
  for (int i = 0; i < 20; ++i) deep += "<p>";
  EXPECT_THAT(Refusal(deep), HasSubstr("nested more than 16 deep"));
  SynthesisOptions options;
  options.ssml = true;
  EXPECT_THROW(Synthesize(R"(<speak><audio src="x.wav"/>Hi.</speak>)", options), Error);
}

// espeak-ng converts an <audio> file it cannot read directly by running `sox` through the shell.
// A `sox` on PATH that leaves a mark shows whether a command ran.
class NoCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directory(dir_ / "bin");
    test::WriteText(dir_ / "bin" / "sox", "#!/bin/sh\ntouch '" + Mark().string() + "'\n");
    std::filesystem::permissions(dir_ / "bin" / "sox", std::filesystem::perms::owner_all);
    test::WriteText(dir_ / "sound.wav", "RIFF, but not a WAV espeak-ng reads");
    const std::string path = (dir_ / "bin").string() + ":" + std::getenv("PATH");
    setenv("PATH", path.c_str(), 1);
  }
  std::filesystem::path Mark() const { return dir_ / "sox_ran"; }
  std::string Ssml() const {
    return "<speak><audio src=\"" + (dir_ / "sound.wav").string() + "\"/>Hi.</speak>";
  }
  test::TempDir dir_;
};

TEST_F(NoCommandTest, EspeakItselfRunsOneSoTheProbeWorks) {
  // In a child process: espeak-ng may crash after the command (the reason for the filter).
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, 0) <= 0) _exit(2);
    espeak_SetSynthCallback([](short*, int, espeak_EVENT*) { return 0; });
    const std::string text = Ssml();
    espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8 | espeakSSML,
                 nullptr, nullptr);
    espeak_Synchronize();
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(std::filesystem::exists(Mark()))
      << "espeak-ng ran no command: the probe proves nothing";
}

TEST_F(NoCommandTest, FaciesRefusesTheSsmlBeforeEspeakSeesIt) {
  SynthesisOptions options;
  options.ssml = true;
  EXPECT_THROW(Synthesize(Ssml(), options), Error);
  // As plain text the tags are only text: espeak-ng acts on them only in SSML mode.
  Synthesize(Ssml(), SynthesisOptions{});
  EXPECT_FALSE(std::filesystem::exists(Mark())) << "a command ran";
}

}  // namespace
}  // namespace facies
