# The `macsi` command line. Each subcommand is one file (*_command.cc) registered in main.cc.
file(GLOB MACSI_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_executable(macsi main.cc ${MACSI_COMMAND_SOURCES})
target_link_libraries(macsi PRIVATE macsi::common CLI11::CLI11)
# The CLI is the outermost composition root: it links every module that exists.
foreach(dep sim sim_ground_truth sim_world_query body action caregiver perception_motion
            perception_appearance perception_categories perception curiosity memory
            experiments_loop experiments_evaluation experiments)
  if(TARGET macsi_${dep})
    target_link_libraries(macsi PRIVATE macsi::${dep})
  endif()
endforeach()
target_compile_options(macsi PRIVATE ${MACSI_WARNINGS})
set_target_properties(macsi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
