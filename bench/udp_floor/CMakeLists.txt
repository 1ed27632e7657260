# The plain-UDP floor of the lock-step message pattern (no middleware):
# bench/distributed divides every rate by it.
add_executable(udp_floor udp_floor.cpp)
