#pragma once
// Test helpers: synthetic textured objects and the location of the shared COIL-20 data.

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/common/random.h"

namespace macsi::appearance::testing {

// The shared data folder: $MACSI_SHARED_DATA, else ../shared/data beside the source tree.
inline std::filesystem::path SharedDataDir() {
  if (const char* d = std::getenv("MACSI_SHARED_DATA"); d && *d) return d;
  const char* src = std::getenv("MACSI_SOURCE_DIR");
  return std::filesystem::path(src && *src ? src : ".") / ".." / "shared" / "data";
}

// COIL-20 if present (the caller skips with a message otherwise).
inline std::optional<std::filesystem::path> CoilDir() {
  const std::filesystem::path d = SharedDataDir() / "coil-20";
  if (std::filesystem::exists(d / "obj1__0.png")) return d;
  return std::nullopt;
}

// A textured synthetic object: random ellipses, rectangles and lines in random colours on a
// size×size canvas, drawn inside a random convex-ish blob that is its mask.
struct SyntheticObject {
  cv::Mat bgr;   // CV_8UC3, black outside the mask
  cv::Mat mask;  // CV_8UC1
};

inline SyntheticObject MakeSyntheticObject(uint64_t seed, int size = 128) {
  Rng rng(seed);
  SyntheticObject o;
  o.bgr = cv::Mat(size, size, CV_8UC3, cv::Scalar(0, 0, 0));
  o.mask = cv::Mat(size, size, CV_8UC1, cv::Scalar(0));
  const cv::Point c(size / 2, size / 2);
  cv::ellipse(o.mask, c, cv::Size(static_cast<int>(size * rng.Uniform(0.3, 0.45)), static_cast<int>(size * rng.Uniform(0.3, 0.45))),
              rng.Uniform(0, 180), 0, 360, cv::Scalar(255), cv::FILLED);
  cv::Mat canvas(size, size, CV_8UC3,
                 cv::Scalar(rng.Uniform(40, 220), rng.Uniform(40, 220), rng.Uniform(40, 220)));
  for (int i = 0; i < 40; ++i) {
    const cv::Scalar col(rng.Uniform(0, 255), rng.Uniform(0, 255), rng.Uniform(0, 255));
    const cv::Point p(rng.UniformInt(size), rng.UniformInt(size));
    switch (rng.UniformInt(3)) {
      case 0:
        cv::ellipse(canvas, p, cv::Size(2 + rng.UniformInt(size / 6), 2 + rng.UniformInt(size / 6)),
                    rng.Uniform(0, 180), 0, 360, col, cv::FILLED);
        break;
      case 1:
        cv::rectangle(canvas, p, p + cv::Point(3 + rng.UniformInt(size / 5), 3 + rng.UniformInt(size / 5)), col, cv::FILLED);
        break;
      default:
        cv::line(canvas, p, cv::Point(rng.UniformInt(size), rng.UniformInt(size)), col, 1 + rng.UniformInt(3));
    }
  }
  canvas.copyTo(o.bgr, o.mask);
  return o;
}

// A 640x480 frame holding object o shrunk into rectangle at, and its mask. masked: only the
// object's masked pixels are pasted over the background (else its whole square).
inline std::pair<cv::Mat, cv::Mat> InFrame(const SyntheticObject& o, const cv::Rect& at, const cv::Scalar& background,
                                           bool masked) {
  cv::Mat frame(480, 640, CV_8UC3, background), mask(480, 640, CV_8UC1, cv::Scalar(0));
  cv::Mat small_bgr, small_mask;
  cv::resize(o.bgr, small_bgr, at.size(), 0, 0, cv::INTER_AREA);
  cv::resize(o.mask, small_mask, at.size(), 0, 0, cv::INTER_NEAREST);
  if (masked) small_bgr.copyTo(frame(at), small_mask);
  else small_bgr.copyTo(frame(at));
  small_mask.copyTo(mask(at));
  return {frame, mask};
}

// A new view of an object: rotation (degrees), scale and shift (pixels) about the centre, plus
// Gaussian pixel noise of standard deviation noise (grey levels).
inline SyntheticObject WarpObject(const SyntheticObject& o, double degrees, double scale, cv::Point2f shift,
                                  double noise, uint64_t seed) {
  const cv::Point2f c(o.bgr.cols / 2.f, o.bgr.rows / 2.f);
  cv::Mat A = cv::getRotationMatrix2D(c, degrees, scale);
  A.at<double>(0, 2) += shift.x;
  A.at<double>(1, 2) += shift.y;
  SyntheticObject w;
  cv::warpAffine(o.bgr, w.bgr, A, o.bgr.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::warpAffine(o.mask, w.mask, A, o.mask.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  if (noise > 0) {
    Rng rng(seed);
    for (int y = 0; y < w.bgr.rows; ++y) {
      cv::Vec3b* p = w.bgr.ptr<cv::Vec3b>(y);
      for (int x = 0; x < w.bgr.cols; ++x)
        for (int ch = 0; ch < 3; ++ch)
          p[x][ch] = cv::saturate_cast<uint8_t>(p[x][ch] + rng.Normal(0, noise));
    }
  }
  return w;
}

}  // namespace macsi::appearance::testing

namespace macsi::appearance::testing {

// A synthetic hand: a skin-coloured palm with four fingers and a thumb, creases and freckles
// (its texture is what keypoints find), on a size×size canvas.
inline SyntheticObject MakeSyntheticHand(uint64_t seed, int size = 128) {
  Rng rng(seed);
  SyntheticObject h;
  h.mask = cv::Mat(size, size, CV_8UC1, cv::Scalar(0));
  const double s = size / 128.0;
  auto P = [&](double x, double y) { return cv::Point(static_cast<int>(x * s), static_cast<int>(y * s)); };
  auto Sz = [&](double a, double b) { return cv::Size(static_cast<int>(a * s), static_cast<int>(b * s)); };
  cv::ellipse(h.mask, P(64, 80), Sz(30, 36), 0, 0, 360, cv::Scalar(255), cv::FILLED);
  for (int f = 0; f < 4; ++f)
    cv::ellipse(h.mask, P(40 + 16 * f, 36), Sz(7, 26 - 3 * std::abs(f - 1.5)), 0, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::ellipse(h.mask, P(28, 88), Sz(8, 22), 50, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::Mat skin(size, size, CV_8UC3, cv::Scalar(120, 150, 205));
  for (int i = 0; i < 25; ++i) {
    const cv::Point a(rng.UniformInt(size), rng.UniformInt(size));
    const cv::Point b = a + cv::Point(rng.UniformInt(30) - 15, rng.UniformInt(30) - 15);
    cv::line(skin, a, b, cv::Scalar(80, 105, 160), 1 + rng.UniformInt(2));
  }
  for (int i = 0; i < 60; ++i)
    cv::circle(skin, cv::Point(rng.UniformInt(size), rng.UniformInt(size)), 1 + rng.UniformInt(2),
               cv::Scalar(95, 120, 175), cv::FILLED);
  h.bgr = cv::Mat(size, size, CV_8UC3, cv::Scalar(0, 0, 0));
  skin.copyTo(h.bgr, h.mask);
  return h;
}

// An object and a hand side by side on a black canvas, the hand overlapping the object's right
// side by overlap pixels (the hand is in front). Returns the masks of both in the canvas.
struct Composite {
  cv::Mat bgr, object_mask, hand_mask, region_mask;
};

inline Composite Compose(const SyntheticObject& object, const SyntheticObject& hand, int overlap) {
  Composite c;
  const int w = object.bgr.cols + hand.bgr.cols - overlap + 40, h = std::max(object.bgr.rows, hand.bgr.rows) + 40;
  c.bgr = cv::Mat(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  c.object_mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  c.hand_mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  const cv::Rect ro(20, 20, object.bgr.cols, object.bgr.rows);
  const cv::Rect rh(20 + object.bgr.cols - overlap, 20, hand.bgr.cols, hand.bgr.rows);
  cv::Mat obgr = object.bgr;
  if (obgr.channels() == 1) cv::cvtColor(obgr, obgr, cv::COLOR_GRAY2BGR);
  obgr.copyTo(c.bgr(ro), object.mask);
  object.mask.copyTo(c.object_mask(ro));
  hand.bgr.copyTo(c.bgr(rh), hand.mask);
  hand.mask.copyTo(c.hand_mask(rh));
  c.object_mask.setTo(0, c.hand_mask);
  c.region_mask = c.object_mask | c.hand_mask;
  return c;
}

}  // namespace macsi::appearance::testing
