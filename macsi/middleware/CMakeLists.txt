# Middleware adapters (layer 5): Fast DDS with ROS 2 conventions, rosbag2 bags, the node and
# launch framework, and the memory node. Modules never include this folder.
find_package(fastrtps 2.9 QUIET)
if(NOT fastrtps_FOUND)
  message(WARNING "macsi: Fast DDS (libfastrtps-dev) not found; middleware not built (run scripts/install-deps.sh)")
  return()
endif()

macsi_cc_library(
  NAME middleware
  HDRS cdr.h messages.h participant.h topic.h
  SRCS cdr.cc messages.cc participant.cc topic.cc
  DEPS macsi::common
  PRIVATE_DEPS fastrtps
)

macsi_cc_test(
  NAME middleware_cdr_test
  SRCS test/cdr_test.cc
  DEPS macsi::middleware
)
