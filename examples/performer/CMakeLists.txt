# puppetry-kinect-eval: performer-space recognition on the real Kinect recordings (issue 8).
add_executable(puppetry-kinect-eval puppetry_kinect_eval.cpp)
puppetry_use_compiled(puppetry-kinect-eval)
target_link_libraries(puppetry-kinect-eval PRIVATE puppetry::puppetry)
target_include_directories(puppetry-kinect-eval PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
target_compile_definitions(puppetry-kinect-eval PRIVATE PUPPETRY_KINECT_EVAL_DEFAULT_DATA="${PUPPETRY_DEFAULT_DATA}")
if(NOT MSVC)
  target_compile_options(puppetry-kinect-eval PRIVATE -Wall -Wextra)
endif()

# puppetry-tracker-noise: the tracker model's measured noise floor (issue 12 item 2).
add_executable(puppetry-tracker-noise puppetry_tracker_noise.cpp)
puppetry_use_compiled(puppetry-tracker-noise)
target_link_libraries(puppetry-tracker-noise PRIVATE puppetry::puppetry)
target_include_directories(puppetry-tracker-noise PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
target_compile_definitions(puppetry-tracker-noise PRIVATE PUPPETRY_KINECT_EVAL_DEFAULT_DATA="${PUPPETRY_DEFAULT_DATA}")
