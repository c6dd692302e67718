// puppetry's version, the one place it is stated: CMakeLists.txt reads these three macros into
// project(VERSION) (and so into the installed package's puppetryConfigVersion.cmake).
#pragma once

#define PUPPETRY_VERSION_MAJOR 0
#define PUPPETRY_VERSION_MINOR 2
#define PUPPETRY_VERSION_PATCH 0

/// MAJOR * 10000 + MINOR * 100 + PATCH, for `#if PUPPETRY_VERSION >= 200`.
#define PUPPETRY_VERSION (PUPPETRY_VERSION_MAJOR * 10000 + PUPPETRY_VERSION_MINOR * 100 + PUPPETRY_VERSION_PATCH)

namespace puppetry {
/// The version as "MAJOR.MINOR.PATCH".
inline constexpr const char* version_string() { return "0.2.0"; }
}  // namespace puppetry
