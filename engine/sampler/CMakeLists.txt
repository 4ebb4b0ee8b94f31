# frogger_sampler: heuristic initial guesses (method.md §8): palm axes from the object's oriented
# box with von Mises–Fisher noise, palm placement, fingertip targets, palm + fingertip IK.
add_library(frogger_sampler STATIC
  hand_layout.cpp
  heuristic_sampler.cpp
  palm_axes.cpp
  palm_fingertip_ik.cpp
  palm_frame.cpp
  random_draws.cpp
  von_mises_fisher.cpp)
target_include_directories(frogger_sampler PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(frogger_sampler
  PUBLIC frogger_common frogger_robot frogger_object Eigen3::Eigen
  PRIVATE frogger_warnings)
set_target_properties(frogger_sampler PROPERTIES POSITION_INDEPENDENT_CODE ON)
