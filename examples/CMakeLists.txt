# Example programs (thin programs over the library) and the optional adapters they use.
# Every directory here with a CMakeLists.txt is built by the normal build.
puppetry_add_component_dirs()
