# Inputs: skeleton sources, the recording format, dataset readers, normalisation, the performer
# simulator and the tracker filter.
set(_inputs_sources test_skeleton_source.cpp test_datasets.cpp test_normaliser.cpp test_simulator.cpp test_filter.cpp)
set(_inputs_libs)
if(TARGET puppetry::json)
  list(APPEND _inputs_sources test_recording.cpp)
  list(APPEND _inputs_libs puppetry::json)
endif()
puppetry_add_test(NAME test_inputs SOURCES ${_inputs_sources} LIBS ${_inputs_libs})
