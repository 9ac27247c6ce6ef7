#pragma once
/// Offscreen MuJoCo rendering on Mesa's OSMesa (no display needed). One GL context per renderer;
/// the context is made current for every call, so several renderers may coexist in one thread.

#include <cstdint>
#include <vector>

#include <mujoco/mujoco.h>

namespace macsi::sim::internal {

class OffscreenRenderer {
 public:
  /// max_width/max_height bound the images this renderer can produce (the model's offscreen
  /// buffer must be at least as large).
  OffscreenRenderer(const mjModel* m, int max_width, int max_height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders camera camid at width x height. rgb: 3 bytes per pixel, rows bottom-up; depth: the
  /// raw [0, 1] depth buffer, rows bottom-up. Either may be null. segmentation: each geom drawn
  /// in the colour (segid + 1) with segid its index in the scene (see GeomOfSegment).
  void Render(const mjModel* m, mjData* d, int camid, int width, int height, bool segmentation,
              uint8_t* rgb, float* depth);

  /// The model geom id drawn with scene index segid in the last render, or -1.
  int GeomOfSegment(int segid) const;

 private:
  void MakeCurrent();
  void* gl_context_ = nullptr;
  std::vector<uint8_t> gl_buffer_;
  int buffer_width_, buffer_height_;
  mjvScene scene_;
  mjrContext context_;
  mjvOption option_;
  mjvCamera camera_;
};

}  // namespace macsi::sim::internal
