# Middleware adapters (layer 5): Fast DDS with ROS 2 conventions, rosbag2 bags, the node and
# launch framework, and the memory node. Modules never include this folder.
find_package(fastrtps 2.9 QUIET)
if(NOT fastrtps_FOUND)
  message(WARNING "macsi: Fast DDS (libfastrtps-dev) not found; middleware not built (run scripts/install-deps.sh)")
  return()
endif()

# transport, messages, sensor adapters, bags, processes and launch
macsi_cc_library(
  NAME middleware
  HDRS cdr.h messages.h participant.h topic.h sensor_topics.h bag.h process.h launch.h stream_bench.h
  SRCS cdr.cc messages.cc participant.cc topic.cc sensor_topics.cc bag.cc process.cc launch.cc
       stream_bench.cc
  DEPS macsi::common
  PRIVATE_DEPS fastrtps SQLite::SQLite3
)

# the memory module over the middleware, and the node framework with the nodes that exist
macsi_cc_library(
  NAME middleware_nodes
  HDRS memory_service.h module_service.h node.h
  SRCS memory_service.cc module_service.cc node.cc
  DEPS macsi::middleware macsi::memory
)

# The macsi CLI links every module in its own list, which predates this folder: add ours.
function(macsi_middleware_link_cli)
  if(TARGET macsi)
    target_link_libraries(macsi PRIVATE macsi::middleware_nodes)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL macsi_middleware_link_cli)

if(MACSI_BUILD_TESTS)
  # a helper process for the multi-process tests
  add_executable(middleware_test_peer test/test_peer.cc)
  target_link_libraries(middleware_test_peer PRIVATE macsi::middleware_nodes)
  target_compile_options(middleware_test_peer PRIVATE ${MACSI_WARNINGS})
  set_target_properties(middleware_test_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
endif()

macsi_cc_test(
  NAME middleware_cdr_test
  SRCS test/cdr_test.cc
  DEPS macsi::middleware
)

foreach(t transport memory_node launch bag multihost module_service)
  macsi_cc_test(
    NAME middleware_${t}_test
    SRCS test/${t}_test.cc
    DEPS macsi::middleware_nodes
    TIMEOUT 120
  )
  if(TARGET middleware_${t}_test)
    add_dependencies(middleware_${t}_test middleware_test_peer)
    target_compile_definitions(middleware_${t}_test PRIVATE
      MACSI_MW_PEER="$<TARGET_FILE:middleware_test_peer>"
      MACSI_MW_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endforeach()
