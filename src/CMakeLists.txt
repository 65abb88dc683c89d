add_library(kousen_core
  kousen/math/transform.cpp
  kousen/geometry/sphere.cpp
  kousen/geometry/triangle.cpp
  kousen/geometry/plane.cpp
  kousen/geometry/metaballs.cpp
  kousen/accel/mesh_shape.cpp
  kousen/geometry/instance.cpp
  kousen/geometry/placement.cpp
  kousen/geometry/cylinder.cpp
  kousen/geometry/disk.cpp
  kousen/geometry/box.cpp
  kousen/geometry/sphere_mesh.cpp
  kousen/math/animated_transform.cpp
  kousen/math/polynomial.cpp
  kousen/accel/linear.cpp
  kousen/geometry/bvh_tree.cpp
  kousen/accel/bvh.cpp
  kousen/accel/bvh8.cpp
  kousen/accel/bvh8_build.cpp
  kousen/rays/ray_file.cpp
  kousen/rays/ray_batch.cpp
  kousen/camera/camera.cpp
  kousen/light/light.cpp
  kousen/light/spherical_triangle.cpp
  kousen/material/bsdf.cpp
  kousen/material/texture.cpp
  kousen/material/microfacet.cpp
  kousen/light/emitters.cpp
  kousen/light/environment.cpp
  kousen/scene/scene.cpp
  kousen/scene/limits.cpp
  kousen/util/error.cpp
  kousen/util/names.cpp
  kousen/scene/json_node.cpp
  kousen/scene/description.cpp
  kousen/scene/json_reader.cpp
  kousen/scene/json_writer.cpp
  kousen/scene/validate.cpp
  kousen/scene/builder.cpp
  kousen/scene/mitsuba_import.cpp
  kousen/scene/spectrum.cpp
  kousen/scene/obj_reader.cpp
  kousen/scene/import_common.cpp
  kousen/scene/pbrt_import.cpp
  kousen/scene/ply_reader.cpp
  kousen/scene/gltf_reader.cpp
  kousen/scene/mesh_file.cpp
  kousen/scene/overrides.cpp
  kousen/scene/scene_loader.cpp
  kousen/render/whitted.cpp
  kousen/render/path.cpp
  kousen/render/aov.cpp
  kousen/sampling/sampler.cpp
  kousen/sampling/filter.cpp
  kousen/render/renderer.cpp
  kousen/render/scene_render.cpp
  kousen/render/denoise.cpp
  kousen/render/features.cpp
  kousen/render/film.cpp
  kousen/render/film_layers.cpp
  kousen/render/checkpoint.cpp
  kousen/render/part_file.cpp
  kousen/image/image_io.cpp
  kousen/image/compare.cpp
  kousen/util/atomic_file.cpp
  kousen/util/parallel.cpp
)
target_include_directories(kousen_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
include(${PROJECT_SOURCE_DIR}/cmake/cie1931.cmake)
target_include_directories(kousen_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(kousen_core
  PUBLIC nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE TBB::tbb tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF OpenEXR::OpenEXR PNG::PNG JPEG::JPEG pugixml::pugixml)
if(KOUSEN_SANITIZE MATCHES "thread")
  target_compile_definitions(kousen_core PRIVATE KOUSEN_PARALLEL_STD_THREADS)
endif()

# The distributed layer: rank 0 deals tiles to MPI ranks (docs/distributed.md).
if(MPI_CXX_FOUND)
  add_library(kousen_distributed
    kousen/distributed/mpi_world.cpp
    kousen/distributed/tile_dealer.cpp
  )
  target_link_libraries(kousen_distributed PUBLIC kousen_core PRIVATE MPI::MPI_CXX)
endif()
