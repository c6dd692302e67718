// puppetry's version, the one place it is stated: CMakeLists.txt reads the three numbers below
// into project(VERSION) (and so into the installed package's puppetryConfigVersion.cmake).
#pragma once

#define PUPPETRY_VERSION_MAJOR 0
#define PUPPETRY_VERSION_MINOR 2
#define PUPPETRY_VERSION_PATCH 0

/// MAJOR * 10000 + MINOR * 100 + PATCH, for `#if PUPPETRY_VERSION >= 200`.
#define PUPPETRY_VERSION (PUPPETRY_VERSION_MAJOR * 10000 + PUPPETRY_VERSION_MINOR * 100 + PUPPETRY_VERSION_PATCH)

#define PUPPETRY_VERSION_STR_(x) #x
#define PUPPETRY_VERSION_STR(x) PUPPETRY_VERSION_STR_(x)
/// "MAJOR.MINOR.PATCH" as a string literal.
#define PUPPETRY_VERSION_STRING \
  PUPPETRY_VERSION_STR(PUPPETRY_VERSION_MAJOR) "." PUPPETRY_VERSION_STR(PUPPETRY_VERSION_MINOR) "." PUPPETRY_VERSION_STR(PUPPETRY_VERSION_PATCH)

namespace puppetry {
/// The version as "MAJOR.MINOR.PATCH".
inline constexpr const char* version_string() { return PUPPETRY_VERSION_STRING; }
}  // namespace puppetry
