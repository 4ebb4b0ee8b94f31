frogger_add_test(test_collision_analytic SOURCES test_collision_analytic.cpp
                 LIBS frogger_collision LABELS unit)
frogger_add_test(test_collision_hand SOURCES test_collision_hand.cpp
                 LIBS frogger_collision LABELS unit)
frogger_add_test(test_collision_allocation SOURCES test_collision_allocation.cpp
                 LIBS frogger_collision LABELS unit)
frogger_add_test(test_sphere_cover SOURCES test_sphere_cover.cpp
                 LIBS frogger_collision LABELS unit)
frogger_add_test(test_gjk_distance SOURCES test_gjk_distance.cpp
                 LIBS frogger_collision LABELS unit)
frogger_add_test(test_broadphase_bounds SOURCES test_broadphase_bounds.cpp
                 LIBS frogger_collision LABELS unit)
frogger_add_test(test_self_pair_reach SOURCES test_self_pair_reach.cpp
                 LIBS frogger_collision LABELS unit)
