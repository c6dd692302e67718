// puppetry — header-only or compiled (fmt's FMT_HEADER_ONLY scheme, stated once): a function
// declared in a header and defined under `#if PUPPETRY_DEFINITIONS` with PUPPETRY_FUNC is
//   - header-only (no puppetry::compiled): defined inline in every TU that includes the header;
//   - compiled (a TU linking puppetry::compiled, PUPPETRY_COMPILED defined by CMake): only
//     declared; its one definition is in the compiled unit (src/instantiate.cpp, which defines
//     PUPPETRY_COMPILED_INSTANTIATING and sees the definitions as ordinary, non-inline ones).
#pragma once

#if defined(PUPPETRY_COMPILED_INSTANTIATING)
#define PUPPETRY_DEFINITIONS 1
#define PUPPETRY_FUNC
#elif defined(PUPPETRY_COMPILED)
#define PUPPETRY_DEFINITIONS 0
#define PUPPETRY_FUNC
#else
#define PUPPETRY_DEFINITIONS 1
#define PUPPETRY_FUNC inline
#endif
