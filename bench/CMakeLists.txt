find_package(benchmark REQUIRED)
add_executable(kousen_bench_kernels kernels.cpp)
target_link_libraries(kousen_bench_kernels PRIVATE kousen_core benchmark::benchmark_main)
add_executable(make_mesh make_mesh.cpp)
target_link_libraries(make_mesh PRIVATE kousen_core)

# The Embree reference for bench/embree_compare.sh, built only where Embree is installed
# (scripts/setup.sh --bench installs it).
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(embree_trace embree_trace.cpp)
  target_link_libraries(embree_trace PRIVATE kousen_core embree TBB::tbb)
endif()
