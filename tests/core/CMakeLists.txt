puppetry_add_test(NAME test_core SOURCES test_skeleton_pose.cpp test_clip.cpp test_joint_map.cpp test_humanoid.cpp test_rotation.cpp)
