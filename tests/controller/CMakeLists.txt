puppetry_add_test(NAME test_controller SOURCES
  test_two_bone_ik.cpp
  test_retarget.cpp)
