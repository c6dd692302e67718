# puppetry-puppet end to end: the shipped demo (no ../shared data), real CMU clips through the
# performer simulator, real Kinect recordings (skipped without ../shared/data), error paths.
if(TARGET puppetry::json AND TARGET puppetry-puppet)
  puppetry_add_test(NAME test_puppet SOURCES test_puppet.cpp test_puppet_trackers.cpp test_build_puppet.cpp LIBS puppetry::json)
  add_dependencies(test_puppet puppetry-puppet)
  target_compile_definitions(test_puppet PRIVATE PUPPETRY_PUPPET_EXE="$<TARGET_FILE:puppetry-puppet>")
else()
  message(STATUS "puppetry: nlohmann-json not found; test_puppet skipped")
endif()
