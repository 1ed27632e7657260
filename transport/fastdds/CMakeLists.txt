# placeholder until the backend lands
add_library(flocktrack_fastdds INTERFACE)
add_library(flocktrack::fastdds ALIAS flocktrack_fastdds)
