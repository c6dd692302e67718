# Default recogniser and evaluation: HeadingFeatures, MotionDatabase labels, Recogniser, the
# puppetry-eval protocols on real clips (bounded), hybrid windows, bad inputs.
if(TARGET puppetry::json)
  puppetry_add_test(NAME test_eval SOURCES test_heading_features.cpp test_recogniser.cpp test_eval_real.cpp LIBS puppetry::json)
  if(TARGET puppetry-eval)
    add_dependencies(test_eval puppetry-eval)
    target_compile_definitions(test_eval PRIVATE PUPPETRY_EVAL_EXE="$<TARGET_FILE:puppetry-eval>")
  endif()
endif()
