# Zero-allocation test (issue 6): a counting global allocator proves the runtime calls (searches,
# features, recogniser, controller update) allocate nothing after construction / warm-up.
puppetry_add_test(NAME test_alloc SOURCES test_alloc.cpp)
if(TARGET puppetry::flann)
  target_link_libraries(test_alloc PRIVATE puppetry::flann)
  target_compile_definitions(test_alloc PRIVATE PUPPETRY_TEST_HAVE_FLANN=1)
endif()
if(TARGET puppetry::json)
  target_link_libraries(test_alloc PRIVATE puppetry::json)
endif()
