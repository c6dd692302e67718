set(_rec_sources test_feature_window.cpp)
set(_rec_libs)
puppetry_add_test(NAME test_recognition SOURCES ${_rec_sources} LIBS ${_rec_libs})
