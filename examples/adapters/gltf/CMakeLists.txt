# glTF 2.0 / VRM animation export (examples/adapters/gltf/gltf.hpp), optional: built only when
# Debian's libtinygltf-dev is found. Debian ships TinyGLTF as a shared library (libtinygltf.so,
# TinyGLTFConfig.cmake with the imported target TinyGLTF::TinyGLTF; see
# /usr/share/doc/libtinygltf-dev/README.Debian), so no TINYGLTF_IMPLEMENTATION is compiled here.
# Users link `puppetry::gltf`, which also defines PUPPETRY_HAVE_TINYGLTF=1.
find_package(TinyGLTF CONFIG QUIET)
if(NOT TinyGLTF_FOUND OR NOT TARGET TinyGLTF::TinyGLTF)
  message(STATUS "puppetry: TinyGLTF not found (Debian libtinygltf-dev); glTF/VRMA export "
                 "(puppetry-inspect --gltf/--vrma, the puppet's character.glb) skipped")
  return()
endif()
# The imported target is directory-scoped; the tools and tests that link puppetry::gltf live elsewhere.
set_target_properties(TinyGLTF::TinyGLTF PROPERTIES IMPORTED_GLOBAL TRUE)
add_library(puppetry_gltf INTERFACE)
add_library(puppetry::gltf ALIAS puppetry_gltf)
target_link_libraries(puppetry_gltf INTERFACE puppetry::puppetry TinyGLTF::TinyGLTF)
target_include_directories(puppetry_gltf INTERFACE ${PUPPETRY_SOURCE_DIR}/examples)
target_compile_definitions(puppetry_gltf INTERFACE PUPPETRY_HAVE_TINYGLTF=1)
message(STATUS "puppetry: TinyGLTF found (${TinyGLTF_CONFIG}); glTF/VRMA export enabled")
