#include "macsi/action/speech.h"

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

extern char** environ;

namespace macsi::action {

void SpeechConfig::Read(YamlReader& r) {
  std::string dir;
  if (r.Read("audio_dir", &dir)) audio_dir = dir;
  r.Read("espeak", &espeak);
  r.Read("voice", &voice);
  r.Read("seconds_per_character", &seconds_per_character);
  r.Finish();
  if (seconds_per_character < 0) Fail(r.context(), ": seconds_per_character must be >= 0");
}

bool SynthesiseWav(const std::string& espeak, const std::string& voice, const std::string& text,
                   const std::filesystem::path& wav, std::string* error) {
  // arguments passed directly (no shell): the text cannot inject commands
  std::vector<std::string> args = {espeak, "-v", voice, "-w", wav.string(), "--", text};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, espeak.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    if (error) *error = "cannot run " + espeak + ": " + std::strerror(rc);
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      if (error) *error = std::string("waitpid: ") + std::strerror(errno);
      return false;
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (error) *error = espeak + " failed with status " + std::to_string(status);
    return false;
  }
  return true;
}

const Utterance& Speaker::Say(const std::string& text, double time_s) {
  Utterance u;
  u.time_s = time_s;
  u.text = text;
  spdlog::info("robot says: \"{}\"", text);
  if (!config_.audio_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(config_.audio_dir, ec);
    const auto path = config_.audio_dir / ("speech_" + std::to_string(transcript_.size()) + ".wav");
    std::string error;
    if (SynthesiseWav(config_.espeak, config_.voice, text, path, &error)) {
      u.wav_path = path.string();
    } else {
      spdlog::warn("speech audio not written: {}", error);
    }
  }
  transcript_.push_back(std::move(u));
  return transcript_.back();
}

}  // namespace macsi::action
