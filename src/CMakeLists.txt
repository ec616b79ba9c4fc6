# One CMakeLists.txt per module, each owned by that module (explicit source lists).
# Order matters: a module may only depend on modules listed before it.
foreach(module core kinematics trajectory scene collision planning io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
