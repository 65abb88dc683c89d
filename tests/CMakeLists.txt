find_package(GTest REQUIRED)

add_executable(kousen_tests
  test_sphere.cpp
  test_quadrics.cpp
  test_description.cpp
  test_triangle.cpp
  test_plane.cpp
  test_camera.cpp
  test_thin_lens.cpp
  test_motion_blur.cpp
  test_optics.cpp
  test_transform.cpp
  test_animated_transform.cpp
  test_sampler.cpp
  test_sampling.cpp
  test_guided_cdf.cpp
  test_bsdf.cpp
  test_spherical_triangle.cpp
  test_emitters.cpp
  test_filter.cpp
  test_texture.cpp
  test_environment.cpp
  test_whitted.cpp
  test_path.cpp
  test_render.cpp
  test_film.cpp
  test_denoise.cpp
  test_robustness.cpp
  test_scene_errors.cpp
  test_obj.cpp
  test_image.cpp
  test_scenes.cpp
  test_bvh.cpp
  test_metaballs.cpp
  test_ply.cpp
  test_gltf.cpp
  test_pbrt_import.cpp
  test_mitsuba_import.cpp
  test_ray_batch.cpp
  test_fuzz_regressions.cpp
)
target_link_libraries(kousen_tests PRIVATE kousen_core GTest::gtest_main fmt::fmt JPEG::JPEG)
target_compile_definitions(kousen_tests PRIVATE
  KOUSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KOUSEN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  KOUSEN_CIE1931_CMF="${KOUSEN_CIE1931_CMF}")
include(GoogleTest)
gtest_discover_tests(kousen_tests DISCOVERY_TIMEOUT 60)

# End-to-end tests of the command line: they run the real binary.
add_executable(kousen_cli_tests test_cli.cpp test_bad_inputs.cpp)
target_link_libraries(kousen_cli_tests PRIVATE kousen_core GTest::gtest_main fmt::fmt)
target_compile_definitions(kousen_cli_tests PRIVATE
  KOUSEN_BINARY="$<TARGET_FILE:kousen>"
  KOUSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(kousen_cli_tests kousen)
gtest_discover_tests(kousen_cli_tests DISCOVERY_TIMEOUT 60)

# mpirun -np N kousen render on loopback (skipped where mpirun or MPI is absent).
add_executable(kousen_mpi_tests test_mpi.cpp)
target_link_libraries(kousen_mpi_tests PRIVATE kousen_core GTest::gtest_main fmt::fmt)
target_compile_definitions(kousen_mpi_tests PRIVATE
  KOUSEN_BINARY="$<TARGET_FILE:kousen>"
  KOUSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KOUSEN_HAVE_MPI=${KOUSEN_HAVE_MPI})
add_dependencies(kousen_mpi_tests kousen)
gtest_discover_tests(kousen_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)

# The Python module's tests (pytest), with the interpreter it was built for.
if(TARGET kousen_python)
  add_test(NAME Python.Module COMMAND ${KOUSEN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES ENVIRONMENT
    "PYTHONPATH=${KOUSEN_PYTHON_MODULE_DIR};KOUSEN_BINARY=$<TARGET_FILE:kousen>")
endif()

# The folders of src/kousen include only downward (docs/architecture.md, "Layers").
add_test(NAME Layers.IncludesPointOnlyDown COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh)
