# tinyxml2 and tinyxml (Debian's libtinyxml2-dev, libtinyxml-dev): the URDF pre-check in
# chain.cpp; linked by name so that find_package(multiarm) needs no extra dependency.
multiarm_add_module(kinematics
  SOURCES
    chain.cpp
    forward_kinematics.cpp
    sin_cos.cpp
    jacobian.cpp
    soa_operators.cpp
    inverse_kinematics.cpp
  DEPENDS multiarm_core Eigen3::Eigen urdfdom::urdfdom_model tinyxml2 tinyxml)
# Highway: sinCos (sin_cos.cpp), compiled for several instruction sets and dispatched at run
# time; without contraction into fused multiply-adds, so that every target gives the same bits.
target_link_libraries(multiarm_kinematics PRIVATE hwy::hwy)
target_include_directories(multiarm_kinematics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(sin_cos.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
