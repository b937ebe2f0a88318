// Reading and writing sound files (libsndfile) and resampling (libsamplerate); the Audio type
// itself is core's (core/audio.h).
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "facies/core/audio.h"

namespace facies {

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
