# frogger_collision: the collision constraints φ_k(q) ≥ d_k of the refinement problem (self,
# link–object, link–table) with gradients, on FCL geometry and the object SDF.
add_library(frogger_collision STATIC
  bounding_sphere.cpp
  collision_evaluator.cpp
  collision_pair.cpp
  collision_scene.cpp
  convex_support.cpp
  gjk_distance.cpp
  lowest_point.cpp
  object_geometry.cpp
  self_pair_reach.cpp
  shape_sampling.cpp
  sphere_cover.cpp)
target_link_libraries(frogger_collision
  PUBLIC frogger_common frogger_robot frogger_object Eigen3::Eigen fcl
  PRIVATE frogger_warnings)
