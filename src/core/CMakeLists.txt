multiarm_add_module(core
  SOURCES error.cpp read_file.cpp parallel.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)
