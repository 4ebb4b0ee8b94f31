# frogger_robot: RobotModel (URDF + hand spec), convex hulls of meshes (read by frogger_object's
# mesh loader, the process's only one), kinematics.
find_package(Qhull REQUIRED)
find_package(tinyxml2 REQUIRED)

add_library(frogger_robot STATIC
  base_pose.cpp
  builtin_robots.cpp
  convex_hull.cpp
  hand_spec.cpp
  kinematics.cpp
  kinematics_data.cpp
  robot_model.cpp
  urdf_validation.cpp)
target_link_libraries(frogger_robot
  PUBLIC frogger_common Eigen3::Eigen fcl
  PRIVATE frogger_warnings frogger_object urdfdom::urdfdom_model Qhull::qhull_r tinyxml2::tinyxml2
          nlohmann_json::nlohmann_json)
