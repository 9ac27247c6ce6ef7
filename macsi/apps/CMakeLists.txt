# The `macsi` command line. Each subcommand is one file (*_command.cc) registered in main.cc.
file(GLOB MACSI_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_executable(macsi main.cc ${MACSI_COMMAND_SOURCES})
target_link_libraries(macsi PRIVATE macsi::common CLI11::CLI11)
# The CLI is the outermost composition root: it links every module that exists.
foreach(dep sim sim_ground_truth sim_world_query body action caregiver perception_motion
            perception_appearance perception_categories perception curiosity memory
            experiments_loop experiments_fig4 experiments_evaluation experiments experiments_distributed)
  if(TARGET macsi_${dep})
    target_link_libraries(macsi PRIVATE macsi::${dep})
  endif()
endforeach()
target_compile_options(macsi PRIVATE ${MACSI_WARNINGS})
set_target_properties(macsi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Command-line behaviour: bad input gives one precise error line and a non-zero exit code.
if(MACSI_BUILD_TESTS)
  set(expect ${CMAKE_CURRENT_SOURCE_DIR}/test/expect_error.sh)
  set(td ${CMAKE_CURRENT_SOURCE_DIR}/test/testdata)
  set(cli_out ${PROJECT_BINARY_DIR}/cli_test_out)
  add_test(NAME cli.unknown_object COMMAND ${expect} "unknown object 'red_beer'.*known objects"
           $<TARGET_FILE:macsi> render --objects red_beer --out ${cli_out}/a)
  add_test(NAME cli.malformed_yaml COMMAND ${expect} "malformed_scene.yaml:[0-9]+:[0-9]+: malformed YAML"
           $<TARGET_FILE:macsi> render --scene ${td}/malformed_scene.yaml --out ${cli_out}/b)
  add_test(NAME cli.object_inside_another COMMAND ${expect} "'cubes'.*inside object 'red_bear'"
           $<TARGET_FILE:macsi> render --scene ${td}/overlapping_scene.yaml --out ${cli_out}/c)
  add_test(NAME cli.unknown_key COMMAND ${expect} "unknown key 'colour'"
           $<TARGET_FILE:macsi> render --scene ${td}/unknown_key_scene.yaml --out ${cli_out}/d)
  add_test(NAME cli.missing_scene_file COMMAND ${expect} "scene.*(not exist|No such)"
           $<TARGET_FILE:macsi> render --scene ${td}/no_such_scene.yaml --out ${cli_out}/e)
  add_test(NAME cli.render_scene COMMAND $<TARGET_FILE:macsi> render --scene ${td}/good_scene.yaml --out ${cli_out}/f)
  add_test(NAME cli.perceive_missing_bag COMMAND ${expect} "bag: .*no_such_bag is neither a bag folder"
           $<TARGET_FILE:macsi> perceive --source bag:${td}/no_such_bag --out ${cli_out}/g)
  # perceive in the simulated world: a still scene (proprioception with every frame), the
  # scripted Fig. 4, and a scene file that does not exist
  add_test(NAME cli.perceive_sim_still COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/perceive_outputs.sh
           ${cli_out}/perceive_still 20 $<TARGET_FILE:macsi> perceive --source sim:${td}/perceive_scene.yaml --frames 20)
  add_test(NAME cli.perceive_sim_fig4 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/perceive_outputs.sh
           ${cli_out}/perceive_fig4 0 $<TARGET_FILE:macsi> perceive --source sim:${td}/perceive_scene.yaml
           --scenario fig4 --side upright)
  set_tests_properties(cli.perceive_sim_fig4 PROPERTIES TIMEOUT 300)
  add_test(NAME cli.perceive_missing_scene COMMAND ${expect} "cannot read .*no_such_scene.yaml: no such file"
           $<TARGET_FILE:macsi> perceive --source sim:${td}/no_such_scene.yaml --out ${cli_out}/h)
  add_test(NAME cli.perceive_scenario_needs_sim COMMAND ${expect} "--scenario fig4 needs --source sim:SCENE"
           $<TARGET_FILE:macsi> perceive --source bag:${td}/no_such_bag --scenario fig4 --out ${cli_out}/i)
  # the experiments check their input before any work (the evaluation database takes seconds to
  # record, a design many minutes to run), and --resume needs something to resume
  add_test(NAME cli.curiosity_unknown_object COMMAND ${expect} "unknown object 'red_beer'.*known objects"
           $<TARGET_FILE:macsi> experiment curiosity --objects red_beer --out ${cli_out}/j)
  add_test(NAME cli.curiosity_zero_steps COMMAND ${expect} "steps must be >= 1"
           $<TARGET_FILE:macsi> experiment curiosity --config ${td}/curiosity_zero_steps.yaml --out ${cli_out}/k)
  add_test(NAME cli.curiosity_resume_nothing COMMAND ${expect} "nothing to resume in .*no_such_run: no run there"
           $<TARGET_FILE:macsi> experiment curiosity --resume ${cli_out}/no_such_run)
  add_test(NAME cli.design_resume_nothing COMMAND ${expect} "nothing to resume in .*no_such_design: no design there"
           $<TARGET_FILE:macsi> experiment curiosity --all-conditions --resume ${cli_out}/no_such_design)
  add_test(NAME cli.push_resume_nothing COMMAND ${expect} "nothing to resume in .*no_such_study: no study there"
           $<TARGET_FILE:macsi> experiment push --resume --out ${cli_out}/no_such_study)
  add_test(NAME cli.push_misspelled_section COMMAND ${expect} "unknown key 'appearence' \\(known keys: action, appearance,"
           $<TARGET_FILE:macsi> experiment push --config ${td}/push_misspelled_key.yaml --out ${cli_out}/l)
  add_test(NAME cli.curiosity_negative_steps COMMAND ${expect} "--steps: must be a whole number >= 1, not '-3'"
           $<TARGET_FILE:macsi> experiment curiosity --steps -3 --out ${cli_out}/m)
  add_test(NAME cli.push_negative_jobs COMMAND ${expect} "--jobs: must be a whole number >= 0, not '-1'"
           $<TARGET_FILE:macsi> experiment push --jobs -1 --out ${cli_out}/n)
  add_test(NAME cli.help COMMAND $<TARGET_FILE:macsi> --help)
  set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "render")
endif()
