// The counting global allocator of test_recognition (tests/support/alloc_hook.hpp, the one hook
// of the suite): its only TU; test_flann.cpp and test_paper_recogniser.cpp read the counter.
#include <alloc_hook.hpp>
