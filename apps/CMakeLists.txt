add_executable(kousen kousen/main.cpp kousen/progress.cpp kousen/render_command.cpp kousen/render_setup.cpp kousen/render_output.cpp kousen/merge_command.cpp kousen/denoise_command.cpp kousen/trace_command.cpp kousen/compare_command.cpp kousen/convert_command.cpp kousen/interrupts.cpp)
target_link_libraries(kousen PRIVATE kousen_core CLI11::CLI11 fmt::fmt)
target_compile_definitions(kousen PRIVATE KOUSEN_VERSION="${PROJECT_VERSION}"
  KOUSEN_HAVE_MPI=${KOUSEN_HAVE_MPI})
if(MPI_CXX_FOUND)
  target_link_libraries(kousen PRIVATE kousen_distributed)
endif()
# The binary sits at the top of the build tree, where the README's commands expect it.
set_target_properties(kousen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
