#include "macsi/sim/depth_noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "macsi/common/error.h"

namespace macsi::sim {

namespace {

// Per-pixel random bits from a counter-based hash (the splitmix64 finaliser of seed + index):
// pixels are independent of each other, so the loop below has no serial dependency through a
// generator state and the CPU overlaps the pixels' arithmetic.
inline uint64_t PixelBits(uint64_t key, uint64_t i) {
  uint64_t z = key + i * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A uniform in [0, 1) from the low 16 bits.
inline float UniformOf(uint64_t bits) { return static_cast<float>(bits & 0xFFFF) * (1.0f / 65536.0f); }

// A standard normal from the upper 48 bits: the sum of four 12-bit uniforms, rescaled
// (Irwin-Hall; tails clipped at 3.5 sigma, good enough for sensor noise and much cheaper than
// Box-Muller).
inline float NormalOf(uint64_t bits) {
  const uint64_t r = bits >> 16;
  const float sum = static_cast<float>((r & 0xFFF) + ((r >> 12) & 0xFFF) + ((r >> 24) & 0xFFF) + (r >> 36)) *
                    (1.0f / 4096.0f);
  return (sum - 2.0f) * 1.7320508f;
}

}  // namespace

void ApplyDepthNoise(cv::Mat& depth, double fx, uint64_t seed, const DepthNoiseConfig& c) {
  MACSI_CHECK(depth.type() == CV_32F && depth.isContinuous());
  const int w = depth.cols, h = depth.rows;
  const float fb = static_cast<float>(fx * c.baseline_m);
  const float step = static_cast<float>(c.disparity_step_px);
  const float inv_step = 1.0f / step;
  const uint64_t key = PixelBits(seed, 0x5DEECE66Dull);
  // Edge shadows, before noise changes depth: the pixels on the far side of a jump between
  // neighbours, and edge_width_px - 1 more beyond them, lose their depth.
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

  // Disparity noise and quantisation. The quantised disparity k * step maps back to depth through
  // a table (k is bounded by the sensor's minimum range). Each pixel depends only on its own depth,
  // drop mark and random bits, so the rows run in parallel stripes and the result does not depend
  // on the split.
  const int stripes = std::max(1, std::min(h / 32, cv::getNumThreads() * 2));
  const float pe = static_cast<float>(c.edge_drop_probability);
  const float pr = static_cast<float>(c.random_drop_probability);
  const float zmin = static_cast<float>(c.min_range_m), zmax = static_cast<float>(c.max_range_m);
  const float offset = static_cast<float>(c.sigma_offset_m), quad = static_cast<float>(c.sigma_quadratic);
  const float z0 = static_cast<float>(c.sigma_z0_m);
  MACSI_CHECK(zmin > 0 && step > 0 && fb > 0, "depth noise: min range, disparity step and f*b must be > 0");
  const int max_k = static_cast<int>(fb / zmin * inv_step * 1.5f) + 8;
  std::vector<float> depth_of_k(static_cast<size_t>(max_k) + 1);
  depth_of_k[0] = 0;
  for (int k = 1; k <= max_k; ++k) depth_of_k[k] = fb / (static_cast<float>(k) * step);
  float* out = depth.ptr<float>();
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    const size_t end = static_cast<size_t>(rows.end) * w;
    for (size_t i = static_cast<size_t>(rows.start) * w; i < end; ++i) {
      const float zi = out[i];
      const uint64_t bits = PixelBits(key, i);
      const float u = UniformOf(bits);
      if (!(zi >= zmin && zi <= zmax) || u < pr || (drop[i] && u < pe + pr)) {
        out[i] = 0;
        continue;
      }
      const float dz = zi - z0;
      const float sigma_z = offset + quad * dz * dz;
      // disparity-domain noise equivalent to sigma_z at this depth: d = f b / z, dd = sigma_z d / z
      const float inv_z = 1.0f / zi;
      float d = fb * inv_z;
      d += NormalOf(bits) * sigma_z * d * inv_z;
      const int k = static_cast<int>(d * inv_step + 0.5f);  // d > 0: the noise is far below d
      out[i] = depth_of_k[std::clamp(k, 0, max_k)];
    }
  }, stripes);
}

}  // namespace macsi::sim
