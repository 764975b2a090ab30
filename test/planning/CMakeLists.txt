p3dx_add_test(planning_quadtree_test SOURCES quadtree_test.cpp LIBS p3dx::planning p3dx_test_support)
p3dx_add_test(planning_astar_test SOURCES astar_test.cpp LIBS p3dx::planning p3dx_test_support)
p3dx_add_test(planning_planner_test SOURCES planner_test.cpp LIBS p3dx::planning p3dx_test_support)
p3dx_add_test(planning_fifth_floor_test SOURCES fifth_floor_test.cpp LIBS p3dx::planning)
