#pragma once
// Readers for the visp-images-data sequences used by the real-data checks (Debian package
// visp-images-data, /usr/share/visp-images-data/ViSP-images/mbt-depth/).
//
// Castle-simu: rendered 640x480 grey images, depth from a second virtual camera 5 cm to the side
// (depth_M_color translation x = -0.05 m, the dataset's reference test uses the same), 16-bit
// depth where 65535 is the 2 m far clipping plane of Config/chateau*.xml (2 / 65536 m per unit),
// intrinsics px = py = 700, u0 = 320, v0 = 240 for both cameras (Config/), and per frame the
// exact pose cMo of the castle in the colour camera (CameraPose/Camera_%03d.txt, 4x4).
//
// castel: real Creative SR300 frames, grey colour images (chateau.xml intrinsics) and depth in
// the depth camera (chateau_depth.xml intrinsics, inverse Brown-Conrady distortion and
// 0.000124986647 m per unit, as in ViSP's tutorial that reads this sequence), depth_M_color.txt
// the colour-to-depth transform.

#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "macsi/common/geometry.h"
#include "macsi/common/rgbd_frame.h"

namespace macsi::perception::testing {

/// The mbt-depth folder, or nullopt when the package is absent (MACSI_VISP_DATA overrides).
std::optional<std::filesystem::path> VispMbtDepthDir();

/// A raw ViSP depth .bin: uint32 height, uint32 width (little endian), then uint16 values.
cv::Mat ReadVispDepthBin(const std::filesystem::path& path);

/// Reprojects depth measured by a camera with the given intrinsics (and optional inverse
/// Brown-Conrady coefficients k1 k2 p1 p2 k3) into the colour camera: colour_T_depth takes depth
/// camera coordinates to colour camera coordinates. Each depth pixel is splatted over the colour
/// pixels it covers, nearest surface kept. Returns CV_32F metres in the colour image.
cv::Mat RegisterDepth(const cv::Mat& depth_m, const CameraIntrinsics& depth_k,
                      const std::array<double, 5>& depth_distortion, const Pose& colour_T_depth,
                      const CameraIntrinsics& colour_k);

struct CastleSimuFrame {
  RgbdFrame frame;  // grey image as BGR, depth registered to it, intrinsics; identity camera pose
  Pose cMo;         // castle pose in the colour camera
};
/// Frame index 1..40 of Castle-simu.
CastleSimuFrame ReadCastleSimu(const std::filesystem::path& mbt_depth_dir, int index);

/// Frame index 0..29 of castel, depth registered to the colour camera; camera pose identity.
RgbdFrame ReadCastel(const std::filesystem::path& mbt_depth_dir, int index);
/// The castle's initial pose in the depth camera from the dataset (chateau.0.pos: t, theta-u).
Pose ReadCastelInitialPose(const std::filesystem::path& mbt_depth_dir);

/// A polygon mask from a text file of "x y" vertex lines (# comments), CV_8U 255 inside.
cv::Mat ReadPolygonMask(const std::filesystem::path& path, cv::Size size);

/// The motion testdata folder (MACSI_SOURCE_DIR or the compiled-in source path).
std::filesystem::path TestdataDir();

}  // namespace macsi::perception::testing
