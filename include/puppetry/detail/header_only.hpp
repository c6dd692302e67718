// puppetry — header-only or compiled (fmt's FMT_HEADER_ONLY scheme, stated once). A function
// declared in a header and defined in a block `#if PUPPETRY_DEFINE(NAME) ... #endif` with
// PUPPETRY_FUNC is
//   - header-only (no puppetry::compiled): defined inline in every TU that includes the header;
//   - compiled (a TU linking puppetry::compiled or puppetry::offline, PUPPETRY_COMPILED defined by
//     CMake): only declared; its one definition is in a compiled unit: the src/compiled/*.cpp or
//     src/offline/*.cpp that compiles NAME defines PUPPETRY_COMPILED_INSTANTIATING and
//     PUPPETRY_INSTANTIATE_NAME 1 before its includes, so it sees block NAME as ordinary,
//     non-inline definitions and every other block as declarations (each block is compiled in
//     exactly one TU; the TUs build in parallel).
// The blocks (each in one header) and the TU that compiles each:
//   runtime, puppetry::compiled: CHARACTER (character.hpp, the facade) in src/compiled/character.cpp;
//     CONTROLLER (control/controller.hpp, ControllerCore) and PUPPET_MODEL_IO (io/puppet_model_io.hpp,
//     save/load) in src/compiled/controller.cpp;
//   offline, puppetry::offline: BUILD_PUPPET (build/build_puppet.hpp) in src/offline/build_puppet.cpp,
//     TRAIN_RECOGNISER (recognition/recogniser.hpp, train_recogniser) in src/offline/train_recogniser.cpp.
#pragma once

#if defined(PUPPETRY_COMPILED_INSTANTIATING) || defined(PUPPETRY_COMPILED)
#define PUPPETRY_HEADER_ONLY 0
#define PUPPETRY_FUNC
#else
#define PUPPETRY_HEADER_ONLY 1
#define PUPPETRY_FUNC inline
#endif

// True where block NAME's definitions are compiled: always header-only, else only in the
// src/*.cpp that instantiates NAME. (An undefined PUPPETRY_INSTANTIATE_NAME is 0 in #if.)
#define PUPPETRY_DEFINE(NAME) (PUPPETRY_HEADER_ONLY || PUPPETRY_INSTANTIATE_##NAME)
