# Adapters are header-only; a subfolder with a CMakeLists.txt builds its example programs
# (e.g. openni/: puppetry-openni-check).
puppetry_add_component_dirs()
