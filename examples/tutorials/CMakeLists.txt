# Tutorials: data-free programs (only the repository's data/demo) that ctest builds and runs.
# puppetry-embed: the README's embedding snippet (docs/embedding.md); its test checks that it
# reaches the agreement of puppetry-puppet on the same demo material within 1 point.
if(TARGET puppetry::json)
  add_executable(puppetry-embed embed.cpp)
  target_link_libraries(puppetry-embed PRIVATE puppetry::puppetry puppetry::json)
  target_include_directories(puppetry-embed PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
  if(NOT MSVC)
    target_compile_options(puppetry-embed PRIVATE -Wall -Wextra)
  endif()
  if(PUPPETRY_BUILD_TESTS AND TARGET puppetry-puppet)
    enable_testing()
    add_test(NAME tutorial_embed
             COMMAND ${CMAKE_COMMAND} -DEMBED=$<TARGET_FILE:puppetry-embed> -DPUPPET=$<TARGET_FILE:puppetry-puppet>
                     -DDEMO=${PUPPETRY_SOURCE_DIR}/data/demo -DOUT=${CMAKE_CURRENT_BINARY_DIR}/embed-check
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_embed.cmake)
  endif()
else()
  message(STATUS "puppetry: nlohmann-json not found; puppetry-embed skipped")
endif()
