# find_package(mujoco) for the MuJoCo peer (benchmarks and test oracle only). Debian's libmujoco-dev 2.2.2
# lists /usr/include/libqhull_r/ in mujoco::mujoco's include directories although no installed package
# provides it (its public headers do not need it), and CMake refuses a target naming a missing path:
# drop the include directories that do not exist. Imported targets are local to the directory, so every
# user includes this file.
find_package(mujoco REQUIRED)
get_target_property(_ntvarm_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_ntvarm_mujoco_existing "")
foreach(dir IN LISTS _ntvarm_mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND _ntvarm_mujoco_existing "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_ntvarm_mujoco_existing}")
