# 3-D: the distributed runtime bit-identical to
# `flocktrack sim` on a dense 3-D flock, Multi-CoM over Fast DDS (3-D cells
# and regions, an obstacle sphere). Domain 30; no other test uses it.
# include()d from tests/process/CMakeLists.txt.
if("fastdds" IN_LIST FLOCKTRACK_BACKENDS)
  flocktrack_process_test(process.threed.fastdds.multi threed.sh process 900 multi 30 fastdds)
endif()
