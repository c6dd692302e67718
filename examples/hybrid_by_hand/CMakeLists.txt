# puppetry-hybrid-by-hand: the controller pipeline wired component by component, as an engine
# with its own frame loop would (retarget -> recognise -> filter -> player -> composer -> A = {C, E, B}).
add_executable(puppetry-hybrid-by-hand hybrid_by_hand.cpp)
puppetry_use_compiled(puppetry-hybrid-by-hand)
target_link_libraries(puppetry-hybrid-by-hand PRIVATE puppetry::puppetry)
target_include_directories(puppetry-hybrid-by-hand PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
if(NOT MSVC)
  target_compile_options(puppetry-hybrid-by-hand PRIVATE -Wall -Wextra)
endif()
