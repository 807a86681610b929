exo_add_library(session session_runner.cpp)
find_package(Threads REQUIRED)
target_link_libraries(exo_session PUBLIC exo::control exo::metrics Threads::Threads)
