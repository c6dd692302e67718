# The shipped demo material (data/demo/), its author tool and the viewer page (headless Chromium
# when installed; skipped with a message otherwise). Needs no ../shared data.
if(TARGET puppetry::json AND TARGET puppetry-author)
  puppetry_add_test(NAME test_demo SOURCES test_demo.cpp LIBS puppetry::json)
  add_dependencies(test_demo puppetry-author)
  target_compile_definitions(test_demo PRIVATE PUPPETRY_AUTHOR_EXE="$<TARGET_FILE:puppetry-author>")
else()
  message(STATUS "puppetry: nlohmann-json not found; test_demo skipped")
endif()
