# puppetry-puppet: clip index -> recogniser + Controller -> timeline.json, character.bvh, index.html.
# Needs nlohmann-json (recordings, timeline); live input when OpenNI2 + NiTE2 were found by
# examples/adapters/openni (PUPPETRY_HAVE_NITE2).
if(TARGET puppetry::json)
  add_executable(puppetry-puppet puppet.cpp)
  puppetry_use_compiled(puppetry-puppet)
  target_link_libraries(puppetry-puppet PRIVATE puppetry::puppetry puppetry::json)
  target_include_directories(puppetry-puppet PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PUPPETRY_SOURCE_DIR}/examples
                             ${PUPPETRY_SOURCE_DIR}/examples/viewer)
  target_compile_definitions(puppetry-puppet PRIVATE PUPPETRY_SOURCE_DIR="${PUPPETRY_SOURCE_DIR}")
  if(PUPPETRY_HAVE_NITE2 AND PUPPETRY_OPENNI2_LIBRARY AND PUPPETRY_NITE2_LIBRARY)
    target_include_directories(puppetry-puppet PRIVATE ${PUPPETRY_OPENNI2_INCLUDE_DIR} ${PUPPETRY_NITE2_INCLUDE_DIR})
    target_link_libraries(puppetry-puppet PRIVATE ${PUPPETRY_OPENNI2_LIBRARY} ${PUPPETRY_NITE2_LIBRARY})
    target_compile_definitions(puppetry-puppet PRIVATE PUPPETRY_HAVE_NITE2=1)
  endif()
  if(NOT MSVC)
    target_compile_options(puppetry-puppet PRIVATE -Wall -Wextra)
  endif()
else()
  message(STATUS "puppetry: nlohmann-json not found; puppetry-puppet skipped")
endif()
# character.glb / character.vrma beside character.bvh when TinyGLTF was found (examples/adapters/gltf).
if(TARGET puppetry-puppet AND TARGET puppetry::gltf)
  target_link_libraries(puppetry-puppet PRIVATE puppetry::gltf)
endif()
