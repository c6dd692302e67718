# Tutorials: data-free programs (only the repository's data/demo) that ctest builds and runs.
# puppetry-embed: the README's embedding snippet (docs/embedding.md); its test, tutorial_embed
# (registered in tests/puppet/CMakeLists.txt: ctest reads tests/), checks that it reaches the
# agreement of puppetry-puppet on the same demo material within 1 point (check_embed.cmake).
if(TARGET puppetry::json)
  add_executable(puppetry-embed embed.cpp)
  target_link_libraries(puppetry-embed PRIVATE puppetry::puppetry puppetry::json)
  target_include_directories(puppetry-embed PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
  if(NOT MSVC)
    target_compile_options(puppetry-embed PRIVATE -Wall -Wextra)
  endif()
else()
  message(STATUS "puppetry: nlohmann-json not found; puppetry-embed skipped")
endif()

# The README's snippet is embed.cpp as written (check_readme.cmake).
if(PUPPETRY_BUILD_TESTS)
  add_test(NAME readme_embed_snippet
           COMMAND ${CMAKE_COMMAND} -DREADME=${PUPPETRY_SOURCE_DIR}/README.md -DEMBED=${CMAKE_CURRENT_SOURCE_DIR}/embed.cpp
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.cmake)
endif()
