set(_rec_sources test_feature_window.cpp test_search_property.cpp test_labels_table.cpp)
set(_rec_libs puppetry::json)
puppetry_add_test(NAME test_recognition SOURCES ${_rec_sources} LIBS ${_rec_libs})
