# Gatun examples: built and run as tests from inside the tree (added by Testing/CMakeLists.txt).
add_subdirectory(Cxx)
