#pragma once
/// The messages macsi exchanges, as C++ structs with their CDR codec.
///
/// Standard data use the ROS 2 (Humble) field layouts, so that a ROS 2 user sees our topics:
/// builtin_interfaces/Time, std_msgs/Header, sensor_msgs/Image, CameraInfo, RegionOfInterest,
/// JointState, geometry_msgs/Point, Quaternion, Vector3, Pose, PoseStamped. Our own messages
/// (`macsi_msgs/msg/...`) are declared in IDL under macsi/middleware/idl/, the schema of record;
/// the structs below follow it field by field (the bag test decodes our bags with an
/// independent reader that parses those IDL files).
///
/// Every struct names its ROS type (kRosType, "pkg/msg/Name"); DdsTypeName() gives the DDS
/// type name ("pkg::msg::dds_::Name_"). Write()/Read() are the CDR codec (see cdr.h); Read()
/// also checks semantic consistency (an Image's data size against height * step, ...).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "macsi/middleware/cdr.h"

namespace macsi::middleware {

/// "pkg/msg/Name" -> "pkg::msg::dds_::Name_" (the ROS 2 DDS type naming).
std::string DdsTypeName(std::string_view ros_type);
/// "pkg::msg::dds_::Name_" -> "pkg/msg/Name"; other names are returned unchanged.
std::string RosTypeName(std::string_view dds_type);

namespace msg {

// ---- builtin_interfaces, std_msgs, geometry_msgs ----------------------------------------------

struct Time {
  static constexpr std::string_view kRosType = "builtin_interfaces/msg/Time";
  int32_t sec = 0;
  uint32_t nanosec = 0;
  bool operator==(const Time&) const = default;
};
/// Seconds <-> Time (nanoseconds rounded; negative times are clamped to 0).
Time TimeFromSeconds(double s);
double Seconds(const Time& t);

struct Header {
  static constexpr std::string_view kRosType = "std_msgs/msg/Header";
  Time stamp;
  std::string frame_id;
  bool operator==(const Header&) const = default;
};

struct Point {
  static constexpr std::string_view kRosType = "geometry_msgs/msg/Point";
  double x = 0, y = 0, z = 0;
  bool operator==(const Point&) const = default;
};
struct Vector3 {
  static constexpr std::string_view kRosType = "geometry_msgs/msg/Vector3";
  double x = 0, y = 0, z = 0;
  bool operator==(const Vector3&) const = default;
};
struct Quaternion {
  static constexpr std::string_view kRosType = "geometry_msgs/msg/Quaternion";
  double x = 0, y = 0, z = 0, w = 1;
  bool operator==(const Quaternion&) const = default;
};
struct Pose {
  static constexpr std::string_view kRosType = "geometry_msgs/msg/Pose";
  Point position;
  Quaternion orientation;
  bool operator==(const Pose&) const = default;
};
struct PoseStamped {
  static constexpr std::string_view kRosType = "geometry_msgs/msg/PoseStamped";
  Header header;
  Pose pose;
  bool operator==(const PoseStamped&) const = default;
};

// ---- sensor_msgs ------------------------------------------------------------------------------

struct Image {
  static constexpr std::string_view kRosType = "sensor_msgs/msg/Image";
  Header header;
  uint32_t height = 0;
  uint32_t width = 0;
  std::string encoding;  ///< "bgr8", "rgb8", "mono8", "32FC1", "16UC1", ...
  uint8_t is_bigendian = 0;
  uint32_t step = 0;     ///< bytes per row
  std::vector<uint8_t> data;
  bool operator==(const Image&) const = default;
};
/// Bytes per pixel of a ROS image encoding, 0 when unknown.
int BytesPerPixel(std::string_view encoding);

struct RegionOfInterest {
  static constexpr std::string_view kRosType = "sensor_msgs/msg/RegionOfInterest";
  uint32_t x_offset = 0, y_offset = 0, height = 0, width = 0;
  bool do_rectify = false;
  bool operator==(const RegionOfInterest&) const = default;
};

struct CameraInfo {
  static constexpr std::string_view kRosType = "sensor_msgs/msg/CameraInfo";
  Header header;
  uint32_t height = 0;
  uint32_t width = 0;
  std::string distortion_model = "plumb_bob";
  std::vector<double> d;
  std::array<double, 9> k{};   ///< row-major intrinsics
  std::array<double, 9> r{};   ///< rectification rotation
  std::array<double, 12> p{};  ///< row-major projection
  uint32_t binning_x = 0, binning_y = 0;
  RegionOfInterest roi;
  bool operator==(const CameraInfo&) const = default;
};

struct JointState {
  static constexpr std::string_view kRosType = "sensor_msgs/msg/JointState";
  Header header;
  std::vector<std::string> name;
  std::vector<double> position;  ///< rad
  std::vector<double> velocity;  ///< rad/s
  std::vector<double> effort;
  bool operator==(const JointState&) const = default;
};

// ---- macsi_msgs (idl/macsi_msgs/msg/*.idl) ----------------------------------------------------

/// What an RGB-D frame carries beyond the images and the intrinsics.
struct FrameInfo {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/FrameInfo";
  Header header;        ///< same stamp as the frame's images
  int64_t index = 0;    ///< frame number within its source
  Pose camera_pose;     ///< T_robot_camera: camera optical frame -> robot frame
  bool operator==(const FrameInfo&) const = default;
};

struct HandState {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/HandState";
  Pose pose;                 ///< palm frame in the robot frame
  Vector3 linear_velocity;   ///< m/s
  Vector3 angular_velocity;  ///< rad/s
  Vector3 wrist_force;       ///< N
  double finger_aperture = 0;
  double finger_touch_left = 0;
  double finger_touch_right = 0;
  bool operator==(const HandState&) const = default;
};

struct Hands {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/Hands";
  Header header;  ///< same stamp as the JointState it completes
  HandState left;
  HandState right;
  bool operator==(const Hands&) const = default;
};

/// Entity categories (constants of SceneEntity and EntityRecord).
enum : uint8_t { kCategoryUnknown = 0, kCategoryObject = 1, kCategoryRobotPart = 2, kCategoryHumanPart = 3 };

struct SceneEntity {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/SceneEntity";
  int64_t id = 0;
  uint8_t category = kCategoryUnknown;
  std::string label;
  Point centroid;              ///< centroid of the visible surface, robot frame, m
  RegionOfInterest box;        ///< bounding box, pixels
  bool moving = false;
  std::vector<int64_t> connected_to;  ///< ids of entities it touches
  std::vector<int64_t> view_ids;      ///< recognised / learnt view ids
  Image mask;                  ///< mono8, may be empty (0 x 0)
  bool operator==(const SceneEntity&) const = default;
};

struct SceneEntities {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/SceneEntities";
  Header header;
  int64_t frame_index = 0;
  std::vector<SceneEntity> entities;
  bool operator==(const SceneEntities&) const = default;
};

struct ActionRequest {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/ActionRequest";
  Header header;
  uint64_t request_id = 0;
  int64_t step = 0;
  std::string action;   ///< push, take, lift, throw, observe, ask_human, speak, look, reach, grasp...
  std::string actor;    ///< robot | human
  int64_t entity_id = -1;
  Point target;         ///< robot frame, m (actions take 3-D targets, never names)
  std::vector<double> parameters;
  std::string text;     ///< what to say, for speech
  bool operator==(const ActionRequest&) const = default;
};

struct ActionOutcome {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/ActionOutcome";
  Header header;
  uint64_t request_id = 0;
  int64_t step = 0;
  bool success = false;
  std::string interrupted_by;  ///< reflex name, empty if none
  double duration_s = 0;
  JointState start_joints;
  Hands start_hands;
  JointState end_joints;
  Hands end_hands;
  bool operator==(const ActionOutcome&) const = default;
};

struct CuriosityChoice {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/CuriosityChoice";
  Header header;
  int64_t step = 0;
  std::string task;      ///< the chosen object (task)
  std::string strategy;  ///< push | take_lift_throw | ask_human | ...
  std::string actor;     ///< robot | human
  std::vector<double> parameters;
  bool exploration = false;  ///< chosen at random rather than by interest
  bool operator==(const CuriosityChoice&) const = default;
};

struct Competence {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/Competence";
  Header header;
  int64_t step = 0;
  std::string task;
  std::string strategy;
  double competence = 0;
  double interest = 0;
  bool operator==(const Competence&) const = default;
};

/// The step-synchronised clock of a distributed experiment.
struct StepClock {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/StepClock";
  int64_t step = 0;
  std::string phase;   ///< e.g. begin, pre, act, post, end
  Time sim_time;
  bool operator==(const StepClock&) const = default;
};

struct EntityRecord {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/EntityRecord";
  int64_t id = 0;
  uint8_t category = kCategoryUnknown;
  std::string label;
  Point position;          ///< robot frame, m
  double last_seen_s = 0;
  bool on_table = false;
  std::vector<int64_t> view_ids;
  bool operator==(const EntityRecord&) const = default;
};

/// Operations of MemoryRequest.
enum : uint8_t {
  kMemoryUpsert = 1, kMemoryRemove = 2, kMemorySetTask = 3, kMemorySetPeople = 4, kMemorySetStep = 5,
  kMemoryGetEntity = 6, kMemoryGetLabelled = 7, kMemorySnapshot = 8,
};

struct MemoryRequest {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/MemoryRequest";
  std::string client;      ///< the requesting client's unique name
  uint64_t sequence_number = 0;   ///< per client, increasing
  uint8_t op = 0;
  EntityRecord entity;     ///< upsert
  int64_t id = 0;          ///< remove, get_entity
  std::string text;        ///< task (set_task), label (get_labelled)
  std::vector<std::string> people;  ///< set_people
  int64_t step = 0;        ///< set_step
  bool operator==(const MemoryRequest&) const = default;
};

struct MemoryReply {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/MemoryReply";
  std::string client;
  uint64_t sequence_number = 0;
  bool ok = false;         ///< the update is durable / the query succeeded
  std::string error;
  bool found = false;      ///< get_entity, get_labelled
  EntityRecord entity;
  std::vector<EntityRecord> entities;  ///< snapshot
  std::string current_task;
  std::vector<std::string> people_present;
  int64_t step = 0;
  bool operator==(const MemoryReply&) const = default;
};

/// A call to a module served over DDS (module_service.h): operation, JSON arguments, images,
/// opaque state bytes.
struct ModuleRequest {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/ModuleRequest";
  std::string client;
  uint64_t sequence_number = 0;
  int64_t step = 0;
  std::string op;
  std::string arguments;  ///< JSON object
  std::vector<Image> images;
  std::vector<uint8_t> state;
  bool operator==(const ModuleRequest&) const = default;
};

struct ModuleReply {
  static constexpr std::string_view kRosType = "macsi_msgs/msg/ModuleReply";
  std::string client;
  uint64_t sequence_number = 0;
  bool ok = false;
  std::string error;
  std::string results;  ///< JSON object
  std::vector<Image> images;
  std::vector<uint8_t> state;
  bool operator==(const ModuleReply&) const = default;
};

// ---- codec ------------------------------------------------------------------------------------

#define MACSI_MW_CODEC(T)            \
  void Write(CdrWriter& w, const T& m); \
  void Read(CdrReader& r, T* m);
MACSI_MW_CODEC(Time)
MACSI_MW_CODEC(Header)
MACSI_MW_CODEC(Point)
MACSI_MW_CODEC(Vector3)
MACSI_MW_CODEC(Quaternion)
MACSI_MW_CODEC(Pose)
MACSI_MW_CODEC(PoseStamped)
MACSI_MW_CODEC(Image)
MACSI_MW_CODEC(RegionOfInterest)
MACSI_MW_CODEC(CameraInfo)
MACSI_MW_CODEC(JointState)
MACSI_MW_CODEC(FrameInfo)
MACSI_MW_CODEC(HandState)
MACSI_MW_CODEC(Hands)
MACSI_MW_CODEC(SceneEntity)
MACSI_MW_CODEC(SceneEntities)
MACSI_MW_CODEC(ActionRequest)
MACSI_MW_CODEC(ActionOutcome)
MACSI_MW_CODEC(CuriosityChoice)
MACSI_MW_CODEC(Competence)
MACSI_MW_CODEC(StepClock)
MACSI_MW_CODEC(EntityRecord)
MACSI_MW_CODEC(MemoryRequest)
MACSI_MW_CODEC(MemoryReply)
MACSI_MW_CODEC(ModuleRequest)
MACSI_MW_CODEC(ModuleReply)
#undef MACSI_MW_CODEC

/// Writes an image whose pixels live elsewhere (a cv::Mat): the same bytes as Write(Image)
/// without copying the pixels into a vector first.
struct ImageView {
  static constexpr std::string_view kRosType = Image::kRosType;
  const Header* header = nullptr;
  uint32_t height = 0, width = 0;
  std::string_view encoding;
  uint32_t step = 0;
  const uint8_t* rows = nullptr;  ///< first row
  size_t row_stride = 0;          ///< bytes between rows in memory (>= step)
};
void Write(CdrWriter& w, const ImageView& m);

}  // namespace msg
}  // namespace macsi::middleware
