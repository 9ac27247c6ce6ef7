#include "macsi/sim/depth_noise.h"

#include <cmath>
#include <vector>

#include "macsi/common/error.h"

namespace macsi::sim {

namespace {

// A small, fast generator for per-pixel noise (xorshift64*).
struct FastRng {
  uint64_t s;
  explicit FastRng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {
    if (s == 0) s = 1;
  }
  uint64_t Next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 2685821657736338717ull;
  }
  float Uniform() { return static_cast<float>(Next() >> 40) * (1.0f / 16777216.0f); }
  // a standard normal from the sum of four uniforms, rescaled (Irwin-Hall; tails clipped at
  // 3.5 sigma, good enough for sensor noise and much cheaper than Box-Muller)
  float Normal() {
    const uint64_t r = Next();
    const float sum = static_cast<float>((r & 0xFFFF) + ((r >> 16) & 0xFFFF) + ((r >> 32) & 0xFFFF) +
                                         (r >> 48)) * (1.0f / 65536.0f);
    return (sum - 2.0f) * 1.7320508f;
  }
};

}  // namespace

void ApplyDepthNoise(cv::Mat& depth, double fx, uint64_t seed, const DepthNoiseConfig& c) {
  MACSI_CHECK(depth.type() == CV_32F && depth.isContinuous());
  const int w = depth.cols, h = depth.rows;
  const float fb = static_cast<float>(fx * c.baseline_m);
  const float step = static_cast<float>(c.disparity_step_px);
  const float inv_step = 1.0f / step;
  FastRng rng(seed);

  // edge shadows: mark pixels on the far side of a depth jump, before noise changes depth
  std::vector<uint8_t> drop(static_cast<size_t>(w) * h, 0);
  const float jump = static_cast<float>(c.edge_jump_m);
  const float* z = depth.ptr<float>();
  const int band = std::max(1, c.edge_width_px);
  auto mark = [&](int x, int y, int dx, int dy) {
    for (int k = 0; k < band; ++k) {
      const int xx = x + dx * k, yy = y + dy * k;
      if (xx < 0 || yy < 0 || xx >= w || yy >= h) return;
      drop[static_cast<size_t>(yy) * w + xx] = 1;
    }
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float a = z[y * w + x];
      if (x + 1 < w) {
        const float b = z[y * w + x + 1];
        if (a > 0 && b > 0 && std::fabs(a - b) > jump) {
          if (a > b) mark(x, y, -1, 0); else mark(x + 1, y, 1, 0);
        }
      }
      if (y + 1 < h) {
        const float b = z[(y + 1) * w + x];
        if (a > 0 && b > 0 && std::fabs(a - b) > jump) {
          if (a > b) mark(x, y, 0, -1); else mark(x, y + 1, 0, 1);
        }
      }
    }
  }

  const float pe = static_cast<float>(c.edge_drop_probability);
  const float pr = static_cast<float>(c.random_drop_probability);
  const float zmin = static_cast<float>(c.min_range_m), zmax = static_cast<float>(c.max_range_m);
  float* out = depth.ptr<float>();
  for (size_t i = 0; i < drop.size(); ++i) {
    const float zi = out[i];
    const float u = rng.Uniform();
    if (!(zi >= zmin && zi <= zmax) || u < pr || (drop[i] && u < pe + pr)) {
      out[i] = 0;
      continue;
    }
    const float dz = zi - static_cast<float>(c.sigma_z0_m);
    const float sigma_z = static_cast<float>(c.sigma_offset_m) + static_cast<float>(c.sigma_quadratic) * dz * dz;
    // disparity-domain noise equivalent to sigma_z at this depth
    float d = fb / zi;
    d += rng.Normal() * sigma_z * fb / (zi * zi);
    d = std::nearbyint(d * inv_step) * step;
    out[i] = d > 0 ? fb / d : 0.0f;
  }
}

}  // namespace macsi::sim
