macsi_cc_library(
  NAME common
  HDRS error.h random.h geometry.h rgbd_frame.h rgbd_source.h proprioception.h file_io.h yaml_reader.h
       time_observer.h
  SRCS rgbd_frame.cc file_io.cc yaml_reader.cc
  DEPS Eigen3::Eigen macsi::opencv yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog
)

macsi_cc_test(
  NAME common_test
  SRCS test/rgbd_frame_test.cc test/yaml_reader_test.cc test/file_io_test.cc test/random_test.cc
  DEPS macsi::common
)
