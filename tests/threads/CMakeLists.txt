# Sharing (issue 7): N controllers in N threads over one recogniser model. Its own executable so
# the ThreadSanitizer tree (tests/sanitize, -DPUPPETRY_TSAN=ON) builds only this target.
find_package(Threads REQUIRED)
puppetry_add_test(NAME test_threads SOURCES test_threads.cpp LIBS Threads::Threads)
