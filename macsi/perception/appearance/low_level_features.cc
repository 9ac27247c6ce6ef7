#include "macsi/perception/appearance/low_level_features.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/seeds.hpp>

#include "macsi/common/error.h"

namespace macsi::appearance {

namespace {

constexpr float kDegToRad = static_cast<float>(3.14159265358979323846 / 180.0);

// Drops mask pixels whose depth is far from the median depth of the masked region.
void TrimMaskByDepth(const cv::Mat& depth, double max_dev, cv::Mat* mask) {
  std::vector<float> values;
  for (int y = 0; y < mask->rows; ++y) {
    const uint8_t* m = mask->ptr<uint8_t>(y);
    const float* d = depth.ptr<float>(y);
    for (int x = 0; x < mask->cols; ++x)
      if (m[x] && d[x] > 0 && std::isfinite(d[x])) values.push_back(d[x]);
  }
  if (values.size() < 16) return;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const float median = values[values.size() / 2];
  for (int y = 0; y < mask->rows; ++y) {
    uint8_t* m = mask->ptr<uint8_t>(y);
    const float* d = depth.ptr<float>(y);
    for (int x = 0; x < mask->cols; ++x)
      if (m[x] && d[x] > 0 && std::abs(d[x] - median) > max_dev) m[x] = 0;
  }
}

void RootSift(cv::Mat* descriptors) {
  for (int r = 0; r < descriptors->rows; ++r) {
    float* d = descriptors->ptr<float>(r);
    double l1 = 0;
    for (int c = 0; c < descriptors->cols; ++c) l1 += std::abs(d[c]);
    const float inv = l1 > 0 ? static_cast<float>(1.0 / l1) : 0.f;
    for (int c = 0; c < descriptors->cols; ++c) d[c] = std::sqrt(std::abs(d[c]) * inv);
  }
}

cv::Mat UnpackBits(const cv::Mat& binary) {
  cv::Mat out(binary.rows, binary.cols * 8, CV_32F);
  for (int r = 0; r < binary.rows; ++r) {
    const uint8_t* b = binary.ptr<uint8_t>(r);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < binary.cols; ++c)
      for (int bit = 0; bit < 8; ++bit) o[c * 8 + bit] = (b[c] >> bit) & 1 ? 1.f : 0.f;
  }
  return out;
}

// Where the crop lies in the input image: an axis-aligned crop's pixel c sits at input position
// origin + (c + 0.5) / scale - 0.5; a resampled one's crop position at to_image * (c, 1).
struct CropFrame {
  cv::Point2d origin;  // input position of an axis-aligned crop's corner, pixels
  double scale = 1;    // crop pixels per input pixel
  std::optional<cv::Matx23d> to_image;  // set for a turned or shifted resampling
  cv::Point2f ToImage(float cx, float cy) const {
    if (to_image) {
      const cv::Matx23d& a = *to_image;
      return {static_cast<float>(a(0, 0) * cx + a(0, 1) * cy + a(0, 2)),
              static_cast<float>(a(1, 0) * cx + a(1, 1) * cy + a(1, 2))};
    }
    return {static_cast<float>(origin.x + (cx + 0.5) / scale - 0.5),
            static_cast<float>(origin.y + (cy + 0.5) / scale - 0.5)};
  }
};

void DetectKeypoints(const cv::Mat& grey, const cv::Mat& mask, const CropFrame& frame,
                     const KeypointConfig& cfg, LowLevelFeatures* out) {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  double upscale = 1;
  if (cfg.type == KeypointType::kSift) {
    cv::Ptr<cv::SIFT> sift = cv::SIFT::create(cfg.max_keypoints, 3, cfg.sift_contrast_threshold,
                                              cfg.sift_edge_threshold, 1.6);
    cv::Mat input = grey;
    if (cfg.pre_blur_px > 0) cv::GaussianBlur(grey, input, cv::Size(0, 0), cfg.pre_blur_px);
    sift->detectAndCompute(input, mask, kps, desc);
    RootSift(&desc);
  } else {
    upscale = cfg.orb_upscale;
    cv::Mat big, big_mask;
    cv::resize(grey, big, cv::Size(), upscale, upscale, cv::INTER_LINEAR);
    cv::resize(mask, big_mask, big.size(), 0, 0, cv::INTER_NEAREST);
    cv::Ptr<cv::ORB> orb = cv::ORB::create(cfg.max_keypoints, 1.2f, 8, cfg.orb_patch_size, 0, 2,
                                           cv::ORB::HARRIS_SCORE, cfg.orb_patch_size, cfg.orb_fast_threshold);
    cv::Mat binary;
    orb->detectAndCompute(big, big_mask, kps, binary);
    desc = binary.empty() ? cv::Mat(0, 256, CV_32F) : UnpackBits(binary);
  }
  if (desc.empty()) desc = cv::Mat(0, DescriptorDim(cfg.type), CV_32F);
  out->descriptors = desc;
  out->keypoints.resize(kps.size());
  for (size_t i = 0; i < kps.size(); ++i) {
    Keypoint& k = out->keypoints[i];
    k.cx = static_cast<float>(kps[i].pt.x / upscale);
    k.cy = static_cast<float>(kps[i].pt.y / upscale);
    k.scale = static_cast<float>(kps[i].size / upscale);
    k.angle = kps[i].angle * kDegToRad;
    const cv::Point2f p = frame.ToImage(k.cx, k.cy);
    k.x = p.x;
    k.y = p.y;
  }
}

void ExtractSuperpixels(const cv::Mat& crop_bgr, const cv::Mat& mask, const CropFrame& frame,
                        const SuperpixelConfig& cfg, LowLevelFeatures* out) {
  cv::Mat lab8, labf, bgrf;
  cv::cvtColor(crop_bgr, lab8, cv::COLOR_BGR2Lab);
  crop_bgr.convertTo(bgrf, CV_32F, 1.0 / 255.0);
  cv::cvtColor(bgrf, labf, cv::COLOR_BGR2Lab);

  cv::Ptr<cv::ximgproc::SuperpixelSEEDS> seeds = cv::ximgproc::createSuperpixelSEEDS(
      crop_bgr.cols, crop_bgr.rows, 3, cfg.num_superpixels, cfg.num_levels, 2, 5, false);
  seeds->iterate(lab8, cfg.iterations);
  cv::Mat labels;
  seeds->getLabels(labels);
  const int n = seeds->getNumberOfSuperpixels();

  // per-label totals
  std::vector<double> all(n, 0), in(n, 0), sx(n, 0), sy(n, 0);
  std::vector<cv::Vec3d> lab(n, cv::Vec3d(0, 0, 0));
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uint8_t* m = mask.ptr<uint8_t>(y);
    const cv::Vec3f* c = labf.ptr<cv::Vec3f>(y);
    for (int x = 0; x < labels.cols; ++x) {
      const int s = l[x];
      all[s] += 1;
      if (!m[x]) continue;
      in[s] += 1;
      sx[s] += x;
      sy[s] += y;
      lab[s] += cv::Vec3d(c[x][0], c[x][1], c[x][2]);
    }
  }
  std::vector<int32_t> index(n, -1);
  for (int s = 0; s < n; ++s) {
    if (in[s] < cfg.min_area_px || in[s] < cfg.min_mask_fraction * all[s]) continue;
    index[s] = static_cast<int32_t>(out->superpixels.size());
    Superpixel sp;
    sp.cx = static_cast<float>(sx[s] / in[s]);
    sp.cy = static_cast<float>(sy[s] / in[s]);
    const cv::Point2f p = frame.ToImage(sp.cx, sp.cy);
    sp.x = p.x;
    sp.y = p.y;
    sp.area = static_cast<float>(in[s]);
    sp.lab = cv::Vec3f(static_cast<float>(lab[s][0] / in[s]), static_cast<float>(lab[s][1] / in[s]),
                       static_cast<float>(lab[s][2] / in[s]));
    out->superpixels.push_back(std::move(sp));
  }

  // adjacency between kept superpixels (4-connected label changes)
  auto link = [&](int a, int b) {
    const int32_t ia = index[a], ib = index[b];
    if (ia < 0 || ib < 0 || ia == ib) return;
    std::vector<int32_t>& na = out->superpixels[ia].neighbours;
    if (std::find(na.begin(), na.end(), ib) == na.end()) {
      na.push_back(ib);
      out->superpixels[ib].neighbours.push_back(ia);
    }
  };
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const int* below = y + 1 < labels.rows ? labels.ptr<int>(y + 1) : nullptr;
    for (int x = 0; x < labels.cols; ++x) {
      if (x + 1 < labels.cols && l[x + 1] != l[x]) link(l[x], l[x + 1]);
      if (below && below[x] != l[x]) link(l[x], below[x]);
    }
  }
  for (Superpixel& sp : out->superpixels) std::sort(sp.neighbours.begin(), sp.neighbours.end());

  // superpixel under each keypoint
  out->keypoint_superpixel.assign(out->keypoints.size(), -1);
  for (size_t i = 0; i < out->keypoints.size(); ++i) {
    const int x = std::clamp(static_cast<int>(std::lround(out->keypoints[i].cx)), 0, labels.cols - 1);
    const int y = std::clamp(static_cast<int>(std::lround(out->keypoints[i].cy)), 0, labels.rows - 1);
    out->keypoint_superpixel[i] = index[labels.at<int>(y, x)];
  }
}

}  // namespace

int DescriptorDim(KeypointType type) { return type == KeypointType::kOrb ? 256 : 128; }

LowLevelFeatures ExtractLowLevelFeatures(const AppearanceInput& input, const AppearanceConfig& config,
                                         const CropResampling& resampling) {
  const cv::Mat& image = input.bgr;
  if (image.empty()) Fail("appearance input: empty image");
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    Fail("appearance input: image must be CV_8UC3 (BGR) or CV_8UC1, got type ", image.type());
  if (!input.mask.empty() && (input.mask.type() != CV_8UC1 || input.mask.size() != image.size()))
    Fail("appearance input: mask must be CV_8UC1 of the image size ", image.cols, "x", image.rows,
         ", got type ", input.mask.type(), " size ", input.mask.cols, "x", input.mask.rows);
  if (!input.depth.empty() && (input.depth.type() != CV_32F || input.depth.size() != image.size()))
    Fail("appearance input: depth must be CV_32F of the image size ", image.cols, "x", image.rows);

  LowLevelFeatures out;
  out.keypoint_type = config.keypoints.type;
  out.descriptors = cv::Mat(0, DescriptorDim(config.keypoints.type), CV_32F);

  cv::Mat mask;
  if (input.mask.empty()) mask = cv::Mat(image.size(), CV_8UC1, cv::Scalar(255));
  else mask = input.mask != 0;
  if (!input.depth.empty() && config.crop.max_depth_deviation_m > 0)
    TrimMaskByDepth(input.depth, config.crop.max_depth_deviation_m, &mask);
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return out;

  // normalised crop: the mask's bounding box plus a margin, longer side rescaled to size_px
  const int margin = config.crop.margin_px;
  const cv::Rect roi = (box + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin)) &
                       cv::Rect(0, 0, image.cols, image.rows);
  double scale = static_cast<double>(config.crop.size_px) / std::max(roi.width, roi.height);
  if (config.crop.scale_steps_per_octave > 0) {
    const double q = config.crop.scale_steps_per_octave;
    scale = std::exp2(std::round(std::log2(scale) * q) / q);
  }
  // colour of the part resampled: the whole image on the lattice, the box otherwise
  auto colour = [](const cv::Mat& part) {
    if (part.channels() == 3) return part;
    cv::Mat bgr;
    cv::cvtColor(part, bgr, cv::COLOR_GRAY2BGR);
    return bgr;
  };
  cv::Mat crop_bgr, crop_mask, grey;
  CropFrame frame;
  if (config.crop.pixel_lattice && scale >= 1) {
    // the crop is a window of the whole image resampled at this scale: the same scene gives the
    // same crop pixels whatever the mask's exact bounding box
    const int u0 = static_cast<int>(std::floor(roi.x * scale)), v0 = static_cast<int>(std::floor(roi.y * scale));
    const int u1 = static_cast<int>(std::ceil(roi.br().x * scale)), v1 = static_cast<int>(std::ceil(roi.br().y * scale));
    const cv::Size crop_size(std::max(1, u1 - u0), std::max(1, v1 - v0));
    frame.origin = {u0 / scale, v0 / scale};
    frame.scale = scale;
    const cv::Matx23d to_crop(scale, 0, 0.5 * scale - 0.5 - u0, 0, scale, 0.5 * scale - 0.5 - v0);
    cv::warpAffine(colour(image), crop_bgr, to_crop, crop_size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::warpAffine(mask, crop_mask, to_crop, crop_size, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  } else if (!resampling.identity() && scale > 1) {
    // the crop sampled phase input pixels off and turned by turn_deg about its centre: crop
    // position u sits at roi position rc + phase + R (u - cc) / scale (rc, cc: the centres)
    const double t = resampling.turn_deg * CV_PI / 180, c = std::cos(t), sn = std::sin(t);
    const double w = roi.width * scale, h = roi.height * scale;
    const cv::Size crop_size(std::max(1, static_cast<int>(std::lround(std::abs(c) * w + std::abs(sn) * h))),
                             std::max(1, static_cast<int>(std::lround(std::abs(sn) * w + std::abs(c) * h))));
    const double ccx = crop_size.width / 2.0 - 0.5, ccy = crop_size.height / 2.0 - 0.5;
    const double rcx = roi.width / 2.0 - 0.5 + resampling.phase.x, rcy = roi.height / 2.0 - 0.5 + resampling.phase.y;
    const double a = c / scale, b = -sn / scale, d = sn / scale, e = c / scale;
    const cv::Matx23d from_crop(a, b, rcx - a * ccx - b * ccy, d, e, rcy - d * ccx - e * ccy);
    cv::Matx23d to_image = from_crop;
    to_image(0, 2) += roi.x;
    to_image(1, 2) += roi.y;
    frame.to_image = to_image;
    const cv::Mat bgr = colour(image(roi));
    cv::warpAffine(bgr, crop_bgr, from_crop, crop_size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
    cv::warpAffine(mask(roi), crop_mask, from_crop, crop_size, cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                   cv::BORDER_CONSTANT, cv::Scalar(0));
  } else {
    frame.origin = {static_cast<double>(roi.x), static_cast<double>(roi.y)};
    frame.scale = scale;
    const cv::Size crop_size(std::max(1, static_cast<int>(std::lround(roi.width * scale))),
                             std::max(1, static_cast<int>(std::lround(roi.height * scale))));
    const int interp = scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR;
    const cv::Mat bgr = colour(image(roi));
    if (crop_size == roi.size()) crop_bgr = bgr.clone();
    else cv::resize(bgr, crop_bgr, crop_size, 0, 0, interp);
    cv::resize(mask(roi), crop_mask, crop_size, 0, 0, cv::INTER_NEAREST);
  }
  cv::cvtColor(crop_bgr, grey, cv::COLOR_BGR2GRAY);

  cv::Mat detect_mask = crop_mask;
  if (config.crop.mask_dilation_px > 0) {
    const int r = config.crop.mask_dilation_px;
    cv::dilate(crop_mask, detect_mask,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  }
  DetectKeypoints(grey, detect_mask, frame, config.keypoints, &out);
  if (config.superpixels.enabled) {
    ExtractSuperpixels(crop_bgr, crop_mask, frame, config.superpixels, &out);
  } else {
    out.keypoint_superpixel.assign(out.keypoints.size(), -1);
  }
  return out;
}

LowLevelFeatures SelectFeatures(const LowLevelFeatures& f, const std::vector<bool>& keep_kp,
                                const std::vector<bool>& keep_sp) {
  MACSI_CHECK(keep_kp.size() == f.keypoints.size() && keep_sp.size() == f.superpixels.size());
  LowLevelFeatures out;
  out.keypoint_type = f.keypoint_type;
  std::vector<int32_t> sp_index(f.superpixels.size(), -1);
  for (size_t s = 0; s < f.superpixels.size(); ++s) {
    if (!keep_sp[s]) continue;
    sp_index[s] = static_cast<int32_t>(out.superpixels.size());
    out.superpixels.push_back(f.superpixels[s]);
  }
  for (Superpixel& sp : out.superpixels) {
    std::vector<int32_t> kept;
    for (int32_t nb : sp.neighbours)
      if (sp_index[nb] >= 0) kept.push_back(sp_index[nb]);
    sp.neighbours = std::move(kept);
  }
  std::vector<int> rows;
  for (size_t i = 0; i < f.keypoints.size(); ++i) {
    if (!keep_kp[i]) continue;
    rows.push_back(static_cast<int>(i));
    out.keypoints.push_back(f.keypoints[i]);
    const int32_t s = i < f.keypoint_superpixel.size() ? f.keypoint_superpixel[i] : -1;
    out.keypoint_superpixel.push_back(s >= 0 ? sp_index[s] : -1);
  }
  out.descriptors = cv::Mat(static_cast<int>(rows.size()), f.descriptors.cols, CV_32F);
  for (size_t r = 0; r < rows.size(); ++r) f.descriptors.row(rows[r]).copyTo(out.descriptors.row(static_cast<int>(r)));
  return out;
}

LowLevelFeatures SelectByMask(const LowLevelFeatures& f, const cv::Mat& mask, bool inside) {
  if (mask.empty() || mask.type() != CV_8UC1) Fail("feature selection: mask must be a non-empty CV_8UC1 image");
  auto on = [&](float x, float y) {
    const int ix = static_cast<int>(std::lround(x)), iy = static_cast<int>(std::lround(y));
    const bool hit = ix >= 0 && iy >= 0 && ix < mask.cols && iy < mask.rows && mask.at<uint8_t>(iy, ix);
    return hit == inside;
  };
  std::vector<bool> kp(f.keypoints.size()), sp(f.superpixels.size());
  for (size_t i = 0; i < kp.size(); ++i) kp[i] = on(f.keypoints[i].x, f.keypoints[i].y);
  for (size_t s = 0; s < sp.size(); ++s) sp[s] = on(f.superpixels[s].x, f.superpixels[s].y);
  return SelectFeatures(f, kp, sp);
}

}  // namespace macsi::appearance
