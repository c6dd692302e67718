# puppetry-author: writes the shipped demo material (data/demo/). Needs nlohmann-json (the
# recording adapter writes performer.jsonl). With TinyGLTF (puppetry::gltf) it also writes the
# engine-style rigs as .glb (--rigs DIR).
if(TARGET puppetry::json)
  add_executable(puppetry-author author.cpp)
  puppetry_use_compiled(puppetry-author)
  target_link_libraries(puppetry-author PRIVATE puppetry::json)
  if(TARGET puppetry::gltf)
    target_link_libraries(puppetry-author PRIVATE puppetry::gltf)
  endif()
  target_include_directories(puppetry-author PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PUPPETRY_SOURCE_DIR}/examples)
  if(NOT MSVC)
    target_compile_options(puppetry-author PRIVATE -Wall -Wextra)
  endif()
else()
  message(STATUS "puppetry: nlohmann-json not found; puppetry-author skipped")
endif()
