# Tutorials: data-free programs (only the repository's data/demo) that ctest builds and runs.
# puppetry-embed: the README's embedding snippet (docs/embedding.md); its test, tutorial_embed
# (registered in tests/puppet/CMakeLists.txt: ctest reads tests/), checks that it reaches the
# agreement of puppetry-puppet on the same demo material within 1 point (check_embed.cmake).
if(TARGET puppetry::json)
  add_executable(puppetry-embed embed.cpp)
  puppetry_use_compiled(puppetry-embed)
  target_link_libraries(puppetry-embed PRIVATE puppetry::puppetry puppetry::json)
  target_include_directories(puppetry-embed PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
  if(NOT MSVC)
    target_compile_options(puppetry-embed PRIVATE -Wall -Wextra)
  endif()
else()
  message(STATUS "puppetry: nlohmann-json not found; puppetry-embed skipped")
endif()

