# flocktrack::target — motion models of the moving target (pure).
add_library(flocktrack_target src/motion.cpp)
add_library(flocktrack::target ALIAS flocktrack_target)
target_include_directories(flocktrack_target PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flocktrack_target PUBLIC flocktrack::common PRIVATE flocktrack::options)
