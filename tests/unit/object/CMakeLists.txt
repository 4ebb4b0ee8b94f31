# Unit tests of engine/object: analytic SDFs, mesh SDF vs analytic oracles, model building,
# file formats, bad input and fuzzed files, raw YCB scans (skipped without ../shared).
frogger_add_test(object_primitive_sdf_test SOURCES primitive_sdf_test.cpp
  LIBS frogger_object LABELS unit)
frogger_add_test(object_mesh_sdf_test SOURCES mesh_sdf_test.cpp test_helpers.cpp
  LIBS frogger_object LABELS unit)
frogger_add_test(object_model_test SOURCES object_model_test.cpp test_helpers.cpp
  LIBS frogger_object assimp::assimp LABELS unit)
frogger_add_test(object_mesh_fuzz_test SOURCES mesh_fuzz_test.cpp test_helpers.cpp
  LIBS frogger_object LABELS unit)
frogger_add_test(object_ycb_sign_test SOURCES ycb_sign_test.cpp
  LIBS frogger_object LABELS unit)
# Under LeakSanitizer: assimp leaks on its own error paths when fed corrupt files.
set_tests_properties(object_mesh_fuzz_test object_model_test PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_assimp.supp")
frogger_add_test(object_builtin_convex_pieces_test SOURCES builtin_convex_pieces_test.cpp
  LIBS frogger_object frogger_robot LABELS unit)
# The hardened loader: sealed IO, allowlist, external references, size prechecks (issue 12).
frogger_add_test(object_mesh_loader_hardening_test SOURCES mesh_loader_hardening_test.cpp
  LIBS frogger_object frogger_robot assimp::assimp LABELS unit)
set_tests_properties(object_mesh_loader_hardening_test PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_assimp.supp")
# Mass properties of open surfaces and soups; convex decompositions that must fit their mesh.
frogger_add_test(object_mass_properties_test SOURCES mass_properties_test.cpp
  LIBS frogger_object LABELS unit)
frogger_add_test(object_convex_pieces_fit_test SOURCES convex_pieces_fit_test.cpp
  LIBS frogger_object LABELS unit)
# Point-cloud and depth-image objects (issue 16): kd-tree, fast winding number, marching
# tetrahedra, normals, outliers, reconstruction vs analytic SDFs, back-projection, bad input.
frogger_add_test(object_point_cloud_test SOURCES point_cloud_test.cpp test_helpers.cpp
  LIBS frogger_object LABELS unit)
frogger_add_test(object_point_surface_accuracy_test SOURCES point_surface_accuracy_test.cpp
  LIBS frogger_object LABELS unit)
frogger_add_test(object_depth_image_test SOURCES depth_image_test.cpp
  LIBS frogger_object LABELS unit)
# The precomputed sign of meshes with holes vs the winding number (issue 14).
frogger_add_test(object_sign_grid_test SOURCES sign_grid_test.cpp test_helpers.cpp
  LIBS frogger_object LABELS unit)
