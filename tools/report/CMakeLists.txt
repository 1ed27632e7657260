# The report tool is a standalone Python script (Debian python3-matplotlib,
# python3-numpy). `flocktrack report` execs it; install it next to the binary.
include(GNUInstallDirs)
install(PROGRAMS flocktrack_report.py DESTINATION ${CMAKE_INSTALL_BINDIR})
