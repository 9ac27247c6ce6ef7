#include "macsi/common/file_io.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "macsi/common/error.h"

namespace macsi {
namespace {

namespace fs = std::filesystem;

TEST(FileIoTest, AtomicWriteReplacesWholeFile) {
  const fs::path p = fs::temp_directory_path() / "macsi_file_io_test" / "a.txt";
  fs::remove_all(p.parent_path());
  WriteFileAtomic(p, "first version");
  WriteFileAtomic(p, "second");
  EXPECT_EQ(ReadFile(p), "second");
  // no temporary files are left behind
  int n = 0;
  for (auto& e : fs::directory_iterator(p.parent_path())) { (void)e; ++n; }
  EXPECT_EQ(n, 1);
  fs::remove_all(p.parent_path());
}

TEST(FileIoTest, FailedWriteKeepsPreviousFile) {
  const fs::path dir = fs::temp_directory_path() / "macsi_file_io_test2";
  fs::remove_all(dir);
  WriteFileAtomic(dir / "keep.txt", "good");
  // a directory where the file should go makes the rename fail
  fs::create_directories(dir / "blocked");
  EXPECT_THROW(WriteFileAtomic(dir / "blocked", "x"), Error);
  EXPECT_EQ(ReadFile(dir / "keep.txt"), "good");
  fs::remove_all(dir);
}

TEST(FileIoTest, MissingFileNamesPath) {
  try {
    ReadFile("/nonexistent/macsi.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/macsi.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace macsi
