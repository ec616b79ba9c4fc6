multiarm_add_module(core
  SOURCES error.cpp
  DEPENDS Eigen3::Eigen)
