# Performer space (issue 8): calibration, stabiliser, performer examples, per-part hysteresis, and
# the leave-one-Kinect-subject-out targets on the real recordings (skipped without them).
set(_perf_libs)
set(_perf_sources test_performer.cpp test_tracker_space.cpp test_step_evidence.cpp)
if(TARGET puppetry::json)
  list(APPEND _perf_sources test_teach_recording.cpp)
  list(APPEND _perf_libs puppetry::json)
endif()
puppetry_add_test(NAME test_performer SOURCES ${_perf_sources} LIBS ${_perf_libs})
