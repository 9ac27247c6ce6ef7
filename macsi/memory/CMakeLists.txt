macsi_cc_library(
  NAME memory
  HDRS episodic_memory.h
  SRCS episodic_memory.cc
  DEPS macsi::common
  PRIVATE_DEPS SQLite::SQLite3
)

macsi_cc_test(
  NAME memory_test
  SRCS test/episodic_memory_test.cc
  DEPS macsi::memory
)
