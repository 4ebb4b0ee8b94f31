# frogger_metrics: contact frames, grasp map and wrench matrix with derivatives, the min-weight
# LP (own dense simplex), the Ferrari-Canny epsilon (qhull) and the Wu et al. baseline residual.

find_package(Qhull CONFIG REQUIRED)

add_library(frogger_metrics STATIC
  friction_pyramid.cpp
  contact_frame.cpp
  contact_input.cpp
  grasp_map.cpp
  wrench_matrix.cpp
  contact_chain_rule.cpp
  min_weight_lp.cpp
  ferrari_canny.cpp
  dense_active_set_qp.cpp
  force_closure_residual.cpp)
target_link_libraries(frogger_metrics
  PUBLIC frogger_common
  PRIVATE Qhull::qhull_r frogger_warnings)
