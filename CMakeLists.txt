cmake_minimum_required(VERSION 3.25)
project(macsi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(MACSI_BUILD_TESTS "Build the test suite" ON)
option(MACSI_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
set(MACSI_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of external test data (COIL-20, YCB); tests that need it skip when it is absent")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(macsi_helpers)
include(macsi_dependencies)

if(MACSI_BUILD_TESTS)
  enable_testing()
endif()

# Layered modules: a lower layer never includes a higher one (see docs/architecture.md).
set(MACSI_MODULES
  common
  perception/motion
  perception/appearance
  perception/categories
  perception
  curiosity
  memory
  middleware
  sim
  body
  action
  caregiver
  experiments
  apps
)
foreach(m ${MACSI_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/macsi/${m}/CMakeLists.txt)
    add_subdirectory(macsi/${m})
  endif()
endforeach()

# The learning loop never sees simulator ground truth nor the caregiver's world-side query.
macsi_forbid_links(
  TARGETS macsi_perception_motion macsi_perception_appearance macsi_perception_categories
          macsi_perception macsi_curiosity macsi_memory macsi_body macsi_action
          macsi_experiments_loop macsi_experiments_fig4 macsi_experiments_distributed macsi_middleware_nodes
  FORBIDDEN macsi_sim_ground_truth macsi_sim_world_query)
