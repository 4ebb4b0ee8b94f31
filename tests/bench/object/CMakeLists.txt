# Benchmarks of engine/object (Google Benchmark) and the generator of assets/objects/*.obj.
add_executable(frogger_generate_objects ${PROJECT_SOURCE_DIR}/assets/objects/generate_objects.cpp)
target_link_libraries(frogger_generate_objects PRIVATE frogger_object frogger_warnings)

add_executable(object_sdf_bench object_sdf_bench.cpp)
target_link_libraries(object_sdf_bench PRIVATE frogger_object fcl benchmark::benchmark frogger_warnings)
target_compile_definitions(object_sdf_bench PRIVATE FROGGER_SHARED_DIR="${FROGGER_SHARED_DIR}")

# Registration time of a point-cloud object (issue 16's 100k points in <= 1 s on one core).
add_executable(point_cloud_bench point_cloud_bench.cpp)
target_link_libraries(point_cloud_bench PRIVATE frogger_object frogger_warnings)

# Grasps refined on a reconstruction from a sampled cloud, judged on the true mesh (issue 16).
add_executable(observation_bench observation_bench.cpp)
target_link_libraries(observation_bench PRIVATE frogger_refine frogger_object frogger_robot frogger_warnings)

# Per-query cost of a raw scan's sign with and without its SignGrid, and the grid's build (issue 14).
add_executable(sign_grid_bench sign_grid_bench.cpp)
target_link_libraries(sign_grid_bench PRIVATE frogger_object frogger_warnings)
target_compile_definitions(sign_grid_bench PRIVATE FROGGER_SHARED_DIR="${FROGGER_SHARED_DIR}")
