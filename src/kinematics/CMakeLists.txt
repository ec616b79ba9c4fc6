# tinyxml2 and tinyxml (Debian's libtinyxml2-dev, libtinyxml-dev): the URDF pre-check in
# chain.cpp; linked by name so that find_package(multiarm) needs no extra dependency.
multiarm_add_module(kinematics
  SOURCES
    chain.cpp
    forward_kinematics.cpp
    jacobian.cpp
    soa_operators.cpp
    inverse_kinematics.cpp
  DEPENDS multiarm_core Eigen3::Eigen urdfdom::urdfdom_model tinyxml2 tinyxml)
