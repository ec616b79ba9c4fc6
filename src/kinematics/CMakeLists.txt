multiarm_add_module(kinematics
  SOURCES
    chain.cpp
    forward_kinematics.cpp
    jacobian.cpp
    soa_operators.cpp
    inverse_kinematics.cpp
  DEPENDS multiarm_core Eigen3::Eigen urdfdom::urdfdom_model)
