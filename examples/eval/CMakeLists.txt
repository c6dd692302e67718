# puppetry-eval: the paper's Sect. 6.2.2 evaluation on real clips, and further protocols.
if(TARGET puppetry::json)
  add_executable(puppetry-eval puppetry_eval.cpp)
  puppetry_use_compiled(puppetry-eval)
  target_link_libraries(puppetry-eval PRIVATE puppetry::puppetry puppetry::json)
  if(TARGET puppetry::flann)
    target_link_libraries(puppetry-eval PRIVATE puppetry::flann)
    target_compile_definitions(puppetry-eval PRIVATE PUPPETRY_EVAL_FLANN=1)
  endif()
  target_include_directories(puppetry-eval PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
  target_compile_definitions(puppetry-eval PRIVATE
    PUPPETRY_EVAL_SOURCE_DIR="${PUPPETRY_SOURCE_DIR}"
    PUPPETRY_EVAL_DEFAULT_DATA="${PUPPETRY_DEFAULT_DATA}")
  if(NOT MSVC)
    target_compile_options(puppetry-eval PRIVATE -Wall -Wextra)
  endif()
else()
  message(STATUS "puppetry: nlohmann-json not found; puppetry-eval skipped")
endif()
