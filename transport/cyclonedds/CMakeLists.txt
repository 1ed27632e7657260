# placeholder until the backend lands
add_library(flocktrack_cyclonedds INTERFACE)
add_library(flocktrack::cyclonedds ALIAS flocktrack_cyclonedds)
