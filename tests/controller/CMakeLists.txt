# The rig tests read the engine rigs back from .glb files (adapters/gltf) when TinyGLTF is found.
set(_controller_libs)
if(TARGET puppetry::gltf)
  set(_controller_libs puppetry::gltf)
endif()
puppetry_add_test(NAME test_controller SOURCES
  test_two_bone_ik.cpp
  test_retarget.cpp
  test_clip_player.cpp
  test_composer.cpp
  test_environment.cpp
  test_objects.cpp
  test_alloc.cpp
  test_runtime.cpp
  test_real_data.cpp
  test_intention_filter.cpp
  test_rig_binding.cpp LIBS ${_controller_libs})
