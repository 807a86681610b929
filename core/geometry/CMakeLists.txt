exo_add_library(geometry convex_polygon.cpp sole_support.cpp)
target_link_libraries(exo_geometry PUBLIC Eigen3::Eigen)
