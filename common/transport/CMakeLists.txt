# flocktrack::transport — the vendor-neutral transport interface and counters.
add_library(flocktrack_transport
  topics.cpp
  counters.cpp
  serialized_size.cpp
  participant.cpp
  domain_ports.cpp
  lock_file.cpp
  domain_lease.cpp
  security_store.cpp
  id_owners.cpp
)
add_library(flocktrack::transport ALIAS flocktrack_transport)
target_include_directories(flocktrack_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(flocktrack_transport PUBLIC Threads::Threads PRIVATE flocktrack::options)
