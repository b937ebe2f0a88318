// Mono audio as float samples: what speech synthesis makes, what recordings are read into,
// and what the video writer muxes (through a WAV file).
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace facies {

struct Audio {
  std::vector<float> samples;  // mono, nominally in [-1, 1]
  int sample_rate = 22050;     // Hz
  double Duration() const {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
};

// Reads any file libsndfile reads (WAV, FLAC, OGG/Vorbis, AIFF, ...), its channels averaged to
// mono. Throws facies::Error naming the file when it is missing, not a regular file, not
// audio, empty, or longer than limits::kMaxAudioSamples frames (read in chunks: a header's frame
// count is never trusted for memory).
Audio ReadAudio(const std::filesystem::path& path);
// The same from the bytes of a file; `source` names it in errors.
Audio AudioFromBytes(std::string_view bytes, std::string_view source);

// Writes a 16-bit PCM WAV file atomically (a temporary file renamed into place). Throws
// facies::Error naming the file.
void WriteWav(const Audio& audio, const std::filesystem::path& path);

// The audio at another sample rate, through libsamplerate's sinc converter.
Audio Resample(const Audio& audio, int sample_rate);

}  // namespace facies
