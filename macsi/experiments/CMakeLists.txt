# Experiments: the composition roots.
#   macsi_experiments             shared run infrastructure (progress, worker processes)
#   macsi_experiments_evaluation  scoring (metrics, evaluation database, ground-truth checks):
#                                 the only consumer of simulator ground truth besides tests
#   macsi_experiments_loop        the experiment loops, wiring the modules in-process
macsi_cc_library(
  NAME experiments
  HDRS progress.h parallel.h run_files.h still_scene.h table_axis.h
  SRCS progress.cc parallel.cc run_files.cc still_scene.cc table_axis.cc
  DEPS macsi::common macsi::perception_motion macsi::perception_appearance
)
target_compile_definitions(macsi_experiments PRIVATE MACSI_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")

macsi_cc_library(
  NAME experiments_evaluation
  HDRS evaluation/metrics.h evaluation/evaluation_set.h
  SRCS evaluation/metrics.cc evaluation/evaluation_set.cc
  DEPS macsi::experiments
)

macsi_cc_test(
  NAME experiments_test
  SRCS test/metrics_test.cc test/table_axis_test.cc
  DEPS macsi::experiments macsi::experiments_evaluation
)

macsi_cc_library(
  NAME experiments_loop
  HDRS curiosity_experiment.h curiosity_modules.h design.h rendered_views.h
  SRCS curiosity_experiment.cc curiosity_modules.cc design.cc rendered_views.cc
  DEPS macsi::experiments macsi::sim macsi::body_mujoco macsi::action
       macsi::caregiver macsi::perception_motion macsi::perception_appearance macsi::curiosity macsi::memory
)

macsi_cc_test(
  NAME experiments_loop_test
  SRCS test/curiosity_experiment_test.cc test/rendered_views_test.cc test/still_scene_test.cc
  DEPS macsi::experiments_loop macsi::experiments_evaluation
  TIMEOUT 900
)

# Experiment III-A, the push-left study: the loop joins macsi_experiments_loop (and its guard
# against ground truth); its validation against the segmentation render and the true poses joins
# the evaluation, which links the loop for the TruthProbe's TrueObjectLook.
target_sources(macsi_experiments_loop PRIVATE push_experiment.h push_experiment.cc push_statistics.h push_statistics.cc)
target_sources(macsi_experiments_evaluation PRIVATE evaluation/push_validation.h evaluation/push_validation.cc)
target_link_libraries(macsi_experiments_evaluation PUBLIC macsi::sim_ground_truth macsi::experiments_loop)

macsi_cc_test(
  NAME push_statistics_test
  SRCS test/push_statistics_test.cc
  DEPS macsi::experiments_loop
)

macsi_cc_test(
  NAME push_experiment_test
  SRCS test/push_experiment_test.cc
  DEPS macsi::experiments_loop macsi::experiments_evaluation
  TIMEOUT 300
)

# The command line with worker processes (one object each): a study of two objects, one push each.
if(MACSI_BUILD_TESTS)
  add_test(NAME cli.experiment_push_workers
           COMMAND sh -c "rm -rf \"$1\" && \"$0\" experiment push --objects green_box,red_bear --trials 1 --jobs 2 --no-plots --quiet --out \"$1\""
                   $<TARGET_FILE:macsi> ${PROJECT_BINARY_DIR}/cli_test_out/push_workers)
  set_tests_properties(cli.experiment_push_workers PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "\"pushes\": 2")
endif()

# The paper's Fig. 4 as a scripted scenario (robot shows its hand, caregiver puts an object down,
# robot takes it where perception sees it): `macsi perceive --scenario fig4` and its check
# against ground truth share it.
macsi_cc_library(
  NAME experiments_fig4
  HDRS fig4_scenario.h
  SRCS fig4_scenario.cc
  DEPS macsi::sim macsi::body_mujoco macsi::action macsi::caregiver macsi::perception_categories
)

macsi_cc_test(
  NAME fig4_scenario_test
  SRCS test/fig4_scenario_test.cc
  DEPS macsi::experiments_fig4 macsi::sim_ground_truth
  TIMEOUT 300
)

# The same loop distributed: its modules as processes over the middleware (Fast DDS), and the
# conductor's clients of them. Only built with the middleware.
if(TARGET macsi_middleware_nodes)
  macsi_cc_library(
    NAME experiments_distributed
    HDRS distributed/module_wire.h distributed/curiosity_nodes.h
    SRCS distributed/module_wire.cc distributed/curiosity_nodes.cc
    DEPS macsi::experiments_loop macsi::middleware_nodes
  )
  macsi_cc_test(
    NAME experiments_distributed_wire_test
    SRCS distributed/test/module_wire_test.cc
    DEPS macsi::experiments_distributed
  )
endif()

if(TARGET macsi_experiments_distributed AND MACSI_BUILD_TESTS)
  macsi_cc_test(
    NAME experiments_distributed_test
    SRCS distributed/test/distributed_curiosity_test.cc
    DEPS macsi::experiments_distributed macsi::experiments_evaluation macsi::caregiver
    TIMEOUT 300
  )
  # the processes it launches are `macsi node ...`
  add_dependencies(experiments_distributed_test macsi)
  target_compile_definitions(experiments_distributed_test PRIVATE MACSI_BIN="$<TARGET_FILE:macsi>"
                             MACSI_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()
