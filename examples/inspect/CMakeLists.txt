# puppetry-inspect: prints an ASF/AMC or BVH file's joint tree and motion extent, converts to BVH.
add_executable(puppetry-inspect inspect.cpp)
target_link_libraries(puppetry-inspect PRIVATE puppetry::puppetry)
target_include_directories(puppetry-inspect PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
if(NOT MSVC)
  target_compile_options(puppetry-inspect PRIVATE -Wall -Wextra)
endif()
