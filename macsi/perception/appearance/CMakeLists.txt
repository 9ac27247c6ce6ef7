macsi_cc_library(
  NAME perception_appearance
  HDRS appearance_config.h appearance_model.h binary_io.h incremental_dictionary.h inverted_index.h
       kd_forest.h low_level_features.h mid_features.h object_dataset.h
  SRCS appearance_config.cc appearance_model.cc incremental_dictionary.cc inverted_index.cc
       kd_forest.cc low_level_features.cc mid_features.cc object_dataset.cc
  DEPS macsi::common macsi::opencv nlohmann_json::nlohmann_json
)

macsi_cc_test(
  NAME perception_appearance_test
  SRCS test/appearance_config_test.cc test/kd_forest_test.cc test/incremental_dictionary_test.cc
       test/inverted_index_test.cc test/mid_features_test.cc test/low_level_features_test.cc
       test/appearance_model_test.cc test/double_check_test.cc test/coil_test.cc
  DEPS macsi::perception_appearance
  TIMEOUT 300
)

macsi_cc_benchmark(
  NAME perception_appearance_benchmark
  SRCS appearance_benchmark.cc
  DEPS macsi::perception_appearance
)
