// Packaging test consumer: uses only the core (Eigen) target puppetry::puppetry.
#include <puppetry/puppetry.hpp>

#include <cmath>
#include <cstdio>

int main() {
  puppetry::Skeleton s;
  s.add("root", -1, Eigen::Vector3d::Zero());
  s.add("arm", 0, Eigen::Vector3d(1, 0, 0));
  puppetry::Pose p(2);
  p.local[0] = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());
  const auto g = puppetry::global_positions(s, p);
  const bool ok = (g[1] - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12;
  std::printf("consumer core: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
