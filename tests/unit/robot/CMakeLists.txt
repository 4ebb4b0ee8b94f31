find_library(FROGGER_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_package(orocos_kdl REQUIRED)

set(robot_test_data "${CMAKE_CURRENT_SOURCE_DIR}/data")

frogger_add_test(test_robot_model SOURCES test_robot_model.cpp LIBS frogger_robot LABELS unit)
frogger_add_test(test_robot_input_errors SOURCES test_robot_input_errors.cpp
                 LIBS frogger_robot LABELS unit)
frogger_add_test(test_kinematics SOURCES test_kinematics.cpp LIBS frogger_robot LABELS unit)
# KDL (via kdl_parser) is the independent oracle for link poses. kdl_parser's CMake config
# pulls in ROS ament, so the library is found directly.
frogger_add_test(test_kinematics_kdl SOURCES test_kinematics_kdl.cpp
                 LIBS frogger_robot ${FROGGER_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES}
                 LABELS unit)
target_include_directories(test_kinematics_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})

foreach(t test_robot_model test_robot_input_errors test_kinematics test_kinematics_kdl)
  target_compile_definitions(${t} PRIVATE FROGGER_ROBOT_TEST_DATA="${robot_test_data}")
endforeach()

# The Allegro fingertip contact model (θ = π/3 on the tip sphere) from our files and, with
# ../shared, against the FRoGGeR authors' own grasps (read by tests/bench/paper_trials).
frogger_add_test(test_fingertip_model
  SOURCES test_fingertip_model.cpp ${PROJECT_SOURCE_DIR}/tests/bench/paper_trials/paper_trials.cpp
  LIBS frogger_refine nlohmann_json::nlohmann_json LABELS unit)
target_include_directories(test_fingertip_model PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench/paper_trials)
