#pragma once
/// The robot's voice: every utterance is logged (and kept in a transcript); when an audio
/// folder is set, espeak-ng (a Debian package) also synthesises it to a WAV file there.

#include <filesystem>
#include <string>
#include <vector>

namespace macsi {
class YamlReader;
}

namespace macsi::action {

struct SpeechConfig {
  /// Folder for speech_<n>.wav files; empty: no audio (text only).
  std::filesystem::path audio_dir;
  /// The espeak-ng executable and voice.
  std::string espeak = "espeak-ng";
  std::string voice = "en";
  /// Simulated seconds a spoken sentence takes per character (0: speech overlaps the motion).
  double seconds_per_character = 0.0;

  void Read(YamlReader& reader);
};

struct Utterance {
  double time_s = 0;     ///< body clock when spoken
  std::string text;
  std::string wav_path;  ///< empty when no audio was written
};

class Speaker {
 public:
  explicit Speaker(SpeechConfig config = {}) : config_(std::move(config)) {}

  /// Logs the text and, with audio enabled, writes a WAV file. A failing synthesiser is logged
  /// as a warning (the text is still spoken in the log); it never throws.
  const Utterance& Say(const std::string& text, double time_s);

  const std::vector<Utterance>& transcript() const { return transcript_; }
  const SpeechConfig& config() const { return config_; }

 private:
  SpeechConfig config_;
  std::vector<Utterance> transcript_;
};

/// Runs espeak-ng to synthesise text into a WAV file; returns false (with a reason) on failure.
bool SynthesiseWav(const std::string& espeak, const std::string& voice, const std::string& text,
                   const std::filesystem::path& wav, std::string* error);

}  // namespace macsi::action
