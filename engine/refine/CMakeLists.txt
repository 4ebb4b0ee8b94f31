# frogger_refine: the FRoGGeR refinement problem (and the Wu et al. baseline) for NLopt
# LD_SLSQP, the independent feasibility check at q*, and the trial loop over sampled guesses.
add_library(frogger_refine STATIC
  refine_options.cpp
  refine_scene.cpp
  edge_margin.cpp
  grasp_problem.cpp
  grasp_validation.cpp
  refiner.cpp
  trial_loop.cpp)
target_link_libraries(frogger_refine
  PUBLIC frogger_common frogger_robot frogger_object frogger_metrics frogger_collision
         frogger_sampler NLopt::nlopt Threads::Threads
  PRIVATE frogger_warnings)
