multiarm_add_module(core
  SOURCES error.cpp read_file.cpp
  DEPENDS Eigen3::Eigen)
