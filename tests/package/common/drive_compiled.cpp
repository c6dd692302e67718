// Packaging test consumer: links puppetry::compiled (find_package(puppetry COMPONENTS compiled)),
// so the default types come from the library (PUPPETRY_COMPILED: extern templates) and the
// version from <puppetry/version.hpp>.
#include <puppetry/puppetry.hpp>
#include <puppetry/version.hpp>

#include <cstdio>
#include <cstring>

#ifndef PUPPETRY_COMPILED
#error "linking puppetry::compiled must define PUPPETRY_COMPILED"
#endif

int main() {
  const float rows[] = {0.f, 0.f, 1.f, 1.f, 5.f, 5.f};
  const puppetry::BruteForceKnn<float> knn(rows, 3, 2);  // instantiated in the library
  const float q[] = {0.9f, 1.2f};
  int idx[1] = {-1};
  float dist[1] = {0.f};
  const int found = knn.knn(q, 1, 0, knn.size(), idx, dist);
  char v[32];
  std::snprintf(v, sizeof v, "%d.%d.%d", PUPPETRY_VERSION_MAJOR, PUPPETRY_VERSION_MINOR, PUPPETRY_VERSION_PATCH);
  const bool ok = found == 1 && idx[0] == 1 && std::strcmp(v, puppetry::version_string()) == 0;
  std::printf("consumer compiled: %s (puppetry %s)\n", ok ? "ok" : "FAILED", v);
  return ok ? 0 : 1;
}
