#include "macsi/perception/appearance/low_level_features.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"
#include "macsi/perception/appearance/test/test_images.h"

namespace macsi::appearance {
namespace {

using testing::MakeSyntheticObject;
using testing::SyntheticObject;

using testing::InFrame;

// Every keypoint (and superpixel) of f lies in the input image within 4 px of mask.
void ExpectNearMask(const LowLevelFeatures& f, const cv::Mat& mask) {
  cv::Mat near_mask;
  cv::dilate(mask, near_mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
  for (const Keypoint& k : f.keypoints)
    EXPECT_TRUE(near_mask.at<uint8_t>(cvRound(k.y), cvRound(k.x))) << "keypoint at " << k.x << "," << k.y;
  for (const Superpixel& sp : f.superpixels)
    EXPECT_TRUE(near_mask.at<uint8_t>(cvRound(sp.y), cvRound(sp.x))) << "superpixel at " << sp.x << "," << sp.y;
}

TEST(LowLevelFeaturesTest, FeaturesLieOnTheMask) {
  const auto o = MakeSyntheticObject(1);
  AppearanceConfig cfg;
  const LowLevelFeatures f = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, cfg);
  ASSERT_GT(f.keypoints.size(), 30u);
  ASSERT_GT(f.superpixels.size(), 10u);
  EXPECT_EQ(f.descriptors.rows, static_cast<int>(f.keypoints.size()));
  EXPECT_EQ(f.descriptors.cols, 128);
  cv::Mat near_mask;
  cv::dilate(o.mask, near_mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
  for (const Keypoint& k : f.keypoints)
    EXPECT_TRUE(near_mask.at<uint8_t>(cvRound(k.y), cvRound(k.x))) << k.x << "," << k.y;
  for (const Superpixel& s : f.superpixels) {
    EXPECT_TRUE(o.mask.at<uint8_t>(cvRound(s.y), cvRound(s.x)));
    EXPECT_GE(s.lab[0], 0.f);
    EXPECT_LE(s.lab[0], 100.f);
    for (int32_t n : s.neighbours) {
      ASSERT_GE(n, 0);
      ASSERT_LT(n, static_cast<int32_t>(f.superpixels.size()));
    }
  }
  // RootSIFT descriptors have unit L2 norm
  EXPECT_NEAR(cv::norm(f.descriptors.row(0)), 1.0, 1e-3);
}

TEST(LowLevelFeaturesTest, PreBlurKeepsFewerKeypointsOnTheMask) {
  // blurring the crop before detection removes the finest scales: fewer keypoints, none smaller
  // than the smallest found without it, still on the mask
  const auto o = MakeSyntheticObject(1);
  AppearanceConfig plain, blurred;
  blurred.keypoints.pre_blur_px = 2.0;
  const LowLevelFeatures a = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, plain);
  const LowLevelFeatures b = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, blurred);
  ASSERT_GT(b.keypoints.size(), 5u);
  EXPECT_LT(b.keypoints.size(), a.keypoints.size());
  EXPECT_EQ(b.descriptors.rows, static_cast<int>(b.keypoints.size()));
  float smallest_a = 1e9f, smallest_b = 1e9f;
  for (const Keypoint& k : a.keypoints) smallest_a = std::min(smallest_a, k.scale);
  for (const Keypoint& k : b.keypoints) smallest_b = std::min(smallest_b, k.scale);
  EXPECT_GE(smallest_b, smallest_a);
  cv::Mat near_mask;
  cv::dilate(o.mask, near_mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
  for (const Keypoint& k : b.keypoints) EXPECT_TRUE(near_mask.at<uint8_t>(cvRound(k.y), cvRound(k.x)));
  blurred.keypoints.pre_blur_px = -1;
  EXPECT_THROW(blurred.Validate(), Error);
}

TEST(LowLevelFeaturesTest, PhaseShiftResamplesAnEnlargedCropOnly) {
  // the object small in the frame: its crop is enlarged, and half a pixel of phase gives other
  // crop pixels, with keypoints still mapped back onto the object in the image
  const auto o = MakeSyntheticObject(4, 256);
  const auto [frame, mask] = InFrame(o, cv::Rect(300, 200, 72, 72), cv::Scalar(0, 0, 0), false);
  AppearanceConfig cfg;
  const LowLevelFeatures plain = ExtractLowLevelFeatures({frame, mask, {}}, cfg);
  const LowLevelFeatures shifted = ExtractLowLevelFeatures({frame, mask, {}}, cfg, {{0.5, 0.5}});
  ASSERT_GT(plain.keypoints.size(), 20u);
  ASSERT_GT(shifted.keypoints.size(), 20u);
  EXPECT_FALSE(plain.keypoints.size() == shifted.keypoints.size() &&
               cv::norm(plain.descriptors, shifted.descriptors, cv::NORM_INF) == 0);
  ExpectNearMask(shifted, mask);
  // a crop that is not enlarged ignores the phase
  const LowLevelFeatures big = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, cfg);
  const LowLevelFeatures big_shifted = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, cfg, {{0.5, 0.5}});
  ASSERT_EQ(big.keypoints.size(), big_shifted.keypoints.size());
  EXPECT_EQ(cv::norm(big.descriptors, big_shifted.descriptors, cv::NORM_INF), 0);
  cfg.crop.learn_phase_shifts = 4;
  EXPECT_THROW(cfg.Validate(), Error);
}

TEST(LowLevelFeaturesTest, TurnedCropHoldsTheObjectAndMapsBackOntoIt) {
  // a crop turned by 40 degrees holds the whole object (its size grows to the turned box), and
  // its keypoints' and superpixels' image positions fall back onto the object
  const auto o = MakeSyntheticObject(5, 256);
  const auto [frame, mask] = InFrame(o, cv::Rect(200, 150, 90, 60), cv::Scalar(0, 0, 0), false);
  AppearanceConfig cfg;
  const LowLevelFeatures plain = ExtractLowLevelFeatures({frame, mask, {}}, cfg);
  const LowLevelFeatures turned = ExtractLowLevelFeatures({frame, mask, {}}, cfg, {{0, 0}, 40});
  ASSERT_GT(plain.keypoints.size(), 20u);
  const double ratio = static_cast<double>(turned.keypoints.size()) / plain.keypoints.size();
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 1.6);
  ExpectNearMask(turned, mask);
  cfg.crop.learn_turns_deg = -5;
  EXPECT_THROW(cfg.Validate(), Error);
  cfg.crop.learn_turns_deg = 15;
  cfg.crop.learn_turn_steps = 0;
  EXPECT_THROW(cfg.Validate(), Error);
}

TEST(LowLevelFeaturesTest, CropIsScaleNormalised) {
  // the same object at half size in a larger frame gives the crop coordinates of the original
  const auto o = MakeSyntheticObject(2, 256);
  const auto [frame, mask] = InFrame(o, cv::Rect(300, 200, 128, 128), cv::Scalar(0, 0, 0), false);
  AppearanceConfig cfg;
  const LowLevelFeatures big = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, cfg);
  const LowLevelFeatures small = ExtractLowLevelFeatures({frame, mask, {}}, cfg);
  ASSERT_GT(big.keypoints.size(), 20u);
  ASSERT_GT(small.keypoints.size(), 20u);
  const double ratio = static_cast<double>(small.keypoints.size()) / big.keypoints.size();
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 1.6);
  // image coordinates of the small one fall inside its box in the frame
  for (const Keypoint& k : small.keypoints) {
    EXPECT_GE(k.x, 290.f);
    EXPECT_LE(k.x, 438.f);
    EXPECT_GE(k.y, 190.f);
    EXPECT_LE(k.y, 338.f);
  }
}

// Share of a's keypoints that b has at the same image position (within 0.05 px) and orientation.
double SharedKeypoints(const LowLevelFeatures& a, const LowLevelFeatures& b) {
  int same = 0;
  for (const Keypoint& ka : a.keypoints)
    for (const Keypoint& kb : b.keypoints)
      if (std::hypot(ka.x - kb.x, ka.y - kb.y) < 0.05 && std::abs(ka.angle - kb.angle) < 1e-3) {
        ++same;
        break;
      }
  return a.keypoints.empty() ? 0.0 : static_cast<double>(same) / a.keypoints.size();
}

TEST(LowLevelFeaturesTest, OnOnePixelLatticeAMaskOnePixelWiderGivesTheSameKeypoints) {
  // a small object (as the overhead sensor sees a toy) is enlarged about 2.7 times; its mask
  // grows by a pixel, as depth noise makes it do from one frame to the next (128/48 and 128/49,
  // the box plus margins, round to the same eighth of an octave)
  const auto [frame, mask] =
      InFrame(MakeSyntheticObject(3, 256), cv::Rect(301, 203, 40, 40), cv::Scalar(90, 120, 150), true);
  const cv::Rect box = cv::boundingRect(mask);
  cv::Mat wider = mask.clone();
  cv::rectangle(wider, cv::Rect(box.br().x, box.y + box.height / 2 - 2, 1, 4), cv::Scalar(255), cv::FILLED);

  AppearanceConfig exact;
  AppearanceConfig lattice;
  lattice.crop.scale_steps_per_octave = 8;
  lattice.crop.pixel_lattice = true;
  const LowLevelFeatures a = ExtractLowLevelFeatures({frame, mask, {}}, lattice);
  const LowLevelFeatures b = ExtractLowLevelFeatures({frame, wider, {}}, lattice);
  ASSERT_GT(a.keypoints.size(), 10u);
  EXPECT_GT(SharedKeypoints(a, b), 0.9);
  // the exact rescaling resamples the whole crop: most keypoints move or vanish
  const LowLevelFeatures c = ExtractLowLevelFeatures({frame, mask, {}}, exact);
  const LowLevelFeatures d = ExtractLowLevelFeatures({frame, wider, {}}, exact);
  EXPECT_LT(SharedKeypoints(c, d), 0.5);
  // image positions are still those of the object
  for (const Keypoint& k : a.keypoints) {
    EXPECT_GE(k.x, box.x - 6.f);
    EXPECT_LE(k.x, box.br().x + 6.f);
    EXPECT_GE(k.y, box.y - 6.f);
    EXPECT_LE(k.y, box.br().y + 6.f);
  }
}

TEST(LowLevelFeaturesTest, DepthTrimsBackgroundInsideMask) {
  const auto o = MakeSyntheticObject(3);
  cv::Mat depth(o.bgr.size(), CV_32F, cv::Scalar(0.6f));
  depth(cv::Rect(0, 0, 64, 128)).setTo(2.0f);  // the left half is far away
  AppearanceConfig cfg;
  const LowLevelFeatures f = ExtractLowLevelFeatures({o.bgr, o.mask, depth}, cfg);
  for (const Superpixel& s : f.superpixels) EXPECT_GE(s.x, 60.f);
}

TEST(LowLevelFeaturesTest, SelectByMaskSplitsAndRemaps) {
  const auto o = MakeSyntheticObject(4);
  AppearanceConfig cfg;
  const LowLevelFeatures f = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, cfg);
  cv::Mat left(o.mask.size(), CV_8UC1, cv::Scalar(0));
  left(cv::Rect(0, 0, 64, 128)).setTo(255);
  const LowLevelFeatures in = SelectByMask(f, left, true), out = SelectByMask(f, left, false);
  EXPECT_EQ(in.keypoints.size() + out.keypoints.size(), f.keypoints.size());
  EXPECT_EQ(in.superpixels.size() + out.superpixels.size(), f.superpixels.size());
  EXPECT_EQ(in.descriptors.rows, static_cast<int>(in.keypoints.size()));
  for (const Keypoint& k : in.keypoints) EXPECT_LT(k.x, 64.5f);
  for (const Superpixel& s : in.superpixels)
    for (int32_t n : s.neighbours) EXPECT_LT(n, static_cast<int32_t>(in.superpixels.size()));
  for (size_t i = 0; i < in.keypoints.size(); ++i)
    EXPECT_LT(in.keypoint_superpixel[i], static_cast<int32_t>(in.superpixels.size()));
}

TEST(LowLevelFeaturesTest, BadInputIsAnError) {
  AppearanceConfig cfg;
  EXPECT_THROW(ExtractLowLevelFeatures({cv::Mat(), cv::Mat(), cv::Mat()}, cfg), Error);
  const cv::Mat img(32, 32, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_THROW(ExtractLowLevelFeatures({img, cv::Mat(16, 16, CV_8UC1), cv::Mat()}, cfg), Error);
  EXPECT_THROW(ExtractLowLevelFeatures({img, cv::Mat(), cv::Mat(32, 32, CV_16U)}, cfg), Error);
  // an empty mask is no error: there is nothing to see
  const LowLevelFeatures f = ExtractLowLevelFeatures({img, cv::Mat(32, 32, CV_8UC1, cv::Scalar(0)), cv::Mat()}, cfg);
  EXPECT_EQ(f.num_features(), 0);
}

TEST(LowLevelFeaturesTest, OrbGivesBinaryDescriptorsAsFloats) {
  const auto o = MakeSyntheticObject(5);
  AppearanceConfig cfg;
  cfg.keypoints.type = KeypointType::kOrb;
  const LowLevelFeatures f = ExtractLowLevelFeatures({o.bgr, o.mask, {}}, cfg);
  ASSERT_GT(f.keypoints.size(), 20u);
  EXPECT_EQ(f.descriptors.cols, 256);
  for (int c = 0; c < 256; ++c) {
    const float v = f.descriptors.at<float>(0, c);
    EXPECT_TRUE(v == 0.f || v == 1.f);
  }
}

}  // namespace
}  // namespace macsi::appearance
