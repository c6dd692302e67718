# The viewer (viewer_html.hpp, header-only, Eigen only) and puppetry-demo-preview, which loads the
# shipped demo material through the ASF/AMC and recording adapters (nlohmann-json).
if(TARGET puppetry::json)
  add_executable(puppetry-demo-preview demo_preview.cpp)
  puppetry_use_compiled(puppetry-demo-preview)
  target_link_libraries(puppetry-demo-preview PRIVATE puppetry::json)
  target_include_directories(puppetry-demo-preview PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PUPPETRY_SOURCE_DIR}/examples)
  target_compile_definitions(puppetry-demo-preview PRIVATE PUPPETRY_SOURCE_DIR="${PUPPETRY_SOURCE_DIR}")
  if(NOT MSVC)
    target_compile_options(puppetry-demo-preview PRIVATE -Wall -Wextra)
  endif()
else()
  message(STATUS "puppetry: nlohmann-json not found; puppetry-demo-preview skipped")
endif()
