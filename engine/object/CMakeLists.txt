# Object geometry: meshes and analytic primitives, their signed distance fields (with gradient
# and Hessian), mass properties, bounding boxes and the generated builtin test objects.
add_library(frogger_object STATIC
  builtin_objects.cpp
  distance_lower_bound.cpp
  depth_image.cpp
  marching_tetrahedra.cpp
  closest_point_triangle.cpp
  convex_piece_files.cpp
  mass_properties.cpp
  mesh_cleaning.cpp
  mesh_distance_field.cpp
  mesh_loading.cpp
  mesh_size_precheck.cpp
  object_model.cpp
  oriented_bounding_box.cpp
  point_cloud_reconstruction.cpp
  point_denoise.cpp
  point_kd_tree.cpp
  point_neighbours.cpp
  point_normals.cpp
  point_orientation.cpp
  point_outliers.cpp
  point_visibility.cpp
  point_voxel_downsample.cpp
  point_winding_number.cpp
  surface_projection.cpp
  primitive.cpp
  primitive_mesh.cpp
  sealed_io_system.cpp
  sign_grid.cpp
  triangle_bvh.cpp
  winding_number.cpp
)
target_include_directories(frogger_object PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(frogger_object
  PUBLIC frogger_common Eigen3::Eigen
  PRIVATE frogger_warnings assimp::assimp nlohmann_json::nlohmann_json)
set_target_properties(frogger_object PROPERTIES POSITION_INDEPENDENT_CODE ON)
