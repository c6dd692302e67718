# puppetry-puppet end to end: the shipped demo (no ../shared data), real CMU clips through the
# performer simulator, real Kinect recordings (skipped without ../shared/data), error paths; the
# demo rendered at 90 Hz with 30 Hz tracker frames (test_render_rate.cpp, in-process).
if(TARGET puppetry::json AND TARGET puppetry-puppet)
  puppetry_add_test(NAME test_puppet SOURCES test_puppet.cpp test_puppet_trackers.cpp test_build_puppet.cpp test_render_rate.cpp LIBS puppetry::json)
  # test_render_rate.cpp drives the puppet's glue (examples/puppet/puppet.hpp) in-process
  target_include_directories(test_puppet PRIVATE ${PUPPETRY_SOURCE_DIR}/examples/puppet ${PUPPETRY_SOURCE_DIR}/examples/viewer)
  add_dependencies(test_puppet puppetry-puppet)
  target_compile_definitions(test_puppet PRIVATE PUPPETRY_PUPPET_EXE="$<TARGET_FILE:puppetry-puppet>")
else()
  message(STATUS "puppetry: nlohmann-json not found; test_puppet skipped")
endif()

# The tutorial's embedding snippet (examples/tutorials/embed.cpp) on the shipped demo: within 1
# point of puppetry-puppet's agreement (issue 13 "Done when").
if(TARGET puppetry-embed AND TARGET puppetry-puppet)
  set_property(GLOBAL APPEND PROPERTY PUPPETRY_TEST_TARGETS puppetry-embed puppetry-puppet)  # built by puppetry-tests (the sanitizer trees)
  add_test(NAME tutorial_embed
           COMMAND ${CMAKE_COMMAND} -DEMBED=$<TARGET_FILE:puppetry-embed> -DPUPPET=$<TARGET_FILE:puppetry-puppet>
                   -DDEMO=${PUPPETRY_SOURCE_DIR}/data/demo -DOUT=${CMAKE_CURRENT_BINARY_DIR}/embed-check
                   -P ${PUPPETRY_SOURCE_DIR}/examples/tutorials/check_embed.cmake)
endif()

# The README's embedding snippet is examples/tutorials/embed.cpp as written (check_readme.cmake).
add_test(NAME readme_embed_snippet
         COMMAND ${CMAKE_COMMAND} -DREADME=${PUPPETRY_SOURCE_DIR}/README.md -DEMBED=${PUPPETRY_SOURCE_DIR}/examples/tutorials/embed.cpp
                 -P ${PUPPETRY_SOURCE_DIR}/examples/tutorials/check_readme.cmake)
