find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(snell_render_bench render_bench.cpp)
  target_link_libraries(snell_render_bench PRIVATE snell_lib benchmark::benchmark)
endif()

# Ray casting against a mesh, beside Embree 3 when Debian's libembree-dev is installed.
add_executable(snell-bench snell_bench.cpp rayfile.cpp)
target_link_libraries(snell-bench PRIVATE snell_lib)
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_link_libraries(snell-bench PRIVATE embree)
  target_compile_definitions(snell-bench PRIVATE SNELL_HAVE_EMBREE=1)
  message(STATUS "snell-bench: comparing with Embree ${embree_VERSION}")
else()
  message(STATUS "snell-bench: Embree not found, benchmarking snell alone")
endif()

# Means and RMSE of images, for the comparison scripts (bench/cornell.sh).
add_executable(snell-imgstat imgstat.cpp)
target_link_libraries(snell-imgstat PRIVATE snell_lib)

# Per-tile render times, for the distributed scheduler's model (bench/mpi_model.py).
add_executable(snell-tile-costs tile_costs.cpp)
target_link_libraries(snell-tile-costs PRIVATE snell_lib)
