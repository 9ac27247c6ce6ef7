# Every external dependency, found once. All come from Debian packages
# (scripts/install-deps.sh); nothing is downloaded at build time.
include_guard(GLOBAL)

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio features2d flann video
             calib3d ximgproc)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(SQLite3 REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Debian's mujoco target lists /usr/include/libqhull_r without depending on it; libqhull-dev
# provides that folder (see scripts/install-deps.sh).
find_package(mujoco REQUIRED)

if(MACSI_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MACSI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# OpenCV as one interface target.
add_library(macsi_opencv INTERFACE)
target_include_directories(macsi_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(macsi_opencv INTERFACE ${OpenCV_LIBS})
add_library(macsi::opencv ALIAS macsi_opencv)

# CLI11 is header-only; Debian 12 ships headers and a CMake config.
if(NOT TARGET CLI11::CLI11)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()
