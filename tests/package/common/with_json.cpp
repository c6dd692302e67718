// Packaging test consumer: the puppetry::json component (nlohmann-json plus puppetry's io/ headers).
#include <puppetry/core/skeleton.hpp>
#include <puppetry/io/labels_json.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>

int main() {
  const auto j = nlohmann::json::parse(R"({"joints": ["root", "arm"]})");
  puppetry::Skeleton s;
  s.add(j["joints"][0].get<std::string>(), -1, Eigen::Vector3d::Zero());
  s.add(j["joints"][1].get<std::string>(), 0, Eigen::Vector3d(1, 0, 0));
  const bool ok = s.find("arm") == 1;
  std::printf("consumer json: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
