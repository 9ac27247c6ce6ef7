#pragma once
/// The RGB-D stream measurement behind `macsi bench middleware` and the transport tests:
/// one process sends 640x480 RGB-D frames, another receives, checks and times them.

#include <cstdint>
#include <string>
#include <vector>

#include "macsi/common/rgbd_frame.h"
#include "macsi/middleware/participant.h"

namespace macsi::middleware {

/// A frame whose pixels encode its index modulo 16 (checked by FrameMatchesIndex), time_s left to the
/// caller (the bench stores the send time, CLOCK_MONOTONIC, in it).
RgbdFrame MakeTestFrame(int64_t index, int width = 640, int height = 480);
/// True when the frame is MakeTestFrame(index) (every pixel checked on a sparse grid).
bool FrameMatchesIndex(const RgbdFrame& f, int64_t index);
/// CLOCK_MONOTONIC in seconds: comparable between processes of one machine.
double MonotonicSeconds();

struct StreamSendConfig {
  int frames = 300;
  double rate_hz = 30;   ///< 0: as fast as the middleware accepts
  int width = 640, height = 480;
  bool keep_all = false; ///< reliable keep-all (the writer blocks) instead of keep-last
  double wait_subscriber_s = 20;
};
/// Sends the frames once a subscriber matched; returns the frames the middleware accepted.
int SendFrames(Participant& participant, const StreamSendConfig& config);

struct StreamReceiveResult {
  int64_t received = 0;    ///< whole frames
  int64_t in_order = 0;    ///< with the expected next index
  int64_t corrupt = 0;     ///< pixels not matching their index
  int64_t dropped = 0;     ///< incomplete frames discarded by the subscriber
  int64_t rejected = 0;    ///< malformed/oversized messages rejected
  double first_s = 0, last_s = 0;         ///< arrival of the first and last frame, monotonic s
  std::vector<double> latencies_ms;        ///< arrival - time_s per frame
  double Percentile(double q) const;       ///< of latencies_ms
};
/// Receives up to `frames` frames or until no frame came for idle_timeout_s.
/// max_message_bytes: larger parts are rejected (TopicQos::max_message_bytes).
StreamReceiveResult ReceiveFrames(Participant& participant, int frames, double idle_timeout_s, bool keep_all = false,
                                  size_t max_message_bytes = 64u << 20);

}  // namespace macsi::middleware
