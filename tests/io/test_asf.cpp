// ASF/AMC adapter on hand-written files: every part of the Acclaim format and the documented
// conversion to puppetry's world-aligned Skeleton / Pose.
#include <adapters/asf/asf.hpp>

#include "io_samples.hpp"

#include <catch2/catch.hpp>

#include "test_text.hpp"

#include <sstream>
#include <string>

using namespace puppetry;
using namespace puppetry_test;

namespace {

asf::Asf asf_from(const std::string& s, const std::string& name = "test.asf") {
  std::istringstream in(s);
  return asf::parse_asf(in, name);
}

Clip amc_from(const asf::Asf& a, const std::string& s, double fps = 120.0, const std::string& name = "test.amc") {
  std::istringstream in(s);
  return asf::parse_amc(a, in, name, fps);
}

Eigen::Quaterniond rx(double d) { return Eigen::Quaterniond(Eigen::AngleAxisd(d * kDeg, Eigen::Vector3d::UnitX())); }
Eigen::Quaterniond ry(double d) { return Eigen::Quaterniond(Eigen::AngleAxisd(d * kDeg, Eigen::Vector3d::UnitY())); }
Eigen::Quaterniond rz(double d) { return Eigen::Quaterniond(Eigen::AngleAxisd(d * kDeg, Eigen::Vector3d::UnitZ())); }

std::string to_crlf(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '\n') r += '\r';
    r += c;
  }
  return r;
}

}  // namespace

TEST_CASE("ASF parse: sections, bones, dofs, limits, hierarchy", "[io][asf]") {
  const asf::Asf a = asf_from(io_samples::kAsf);
  CHECK(a.version == "1.10");
  CHECK(a.name == "test");
  CHECK(a.units.length == 1.0);
  CHECK(a.units.degrees);
  CHECK(a.documentation.find("hand-written") != std::string::npos);
  REQUIRE(a.skeleton.size() == 4);
  // Depth-first :hierarchy order: root, a, b (child of a), c.
  CHECK(a.skeleton.names == std::vector<std::string>{"root", "a", "b", "c"});
  CHECK(a.skeleton.parents == std::vector<int>{-1, 0, 1, 0});
  CHECK(a.bones[2].dofs == std::vector<asf::Dof>{asf::Dof::rz, asf::Dof::rx});
  REQUIRE(a.bones[2].limits.size() == 2);
  CHECK(a.bones[2].limits[1].first == Approx(-20.0 * kDeg));
  CHECK(a.bones[2].limits[1].second == Approx(20.0 * kDeg));
  CHECK(a.bones[3].dofs.empty());
  CHECK(a.bones[1].id == 1);
  CHECK(a.channel_count == 6 + 1 + 2);
  CHECK(a.bones[2].channel == 7);
  a.skeleton.validate();
}

TEST_CASE("ASF units: lengths in metres = value * 0.0254 / length-unit", "[io][asf]") {
  const asf::Asf inch = asf_from(io_samples::kAsf);
  CHECK(inch.metres_per_unit == Approx(0.0254));
  // offsets[j] = parent bone's direction * length; root children start at the root; tips = own bone.
  CHECK((inch.skeleton.offsets[1] - Eigen::Vector3d::Zero()).norm() < 1e-12);
  CHECK((inch.skeleton.offsets[2] - Eigen::Vector3d(0, 10 * 0.0254, 0)).norm() < 1e-12);
  CHECK((inch.skeleton.tips[2] - Eigen::Vector3d(5 * 0.0254, 0, 0)).norm() < 1e-12);
  CHECK((inch.skeleton.tips[3] - Eigen::Vector3d(0, 0, 2 * 0.0254)).norm() < 1e-12);
  CHECK(inch.skeleton.tips[0].norm() == 0.0);

  const asf::Asf cmu = asf_from(replace_once(io_samples::kAsf, "length 1.0", "length 0.45"));
  CHECK(cmu.metres_per_unit == Approx(0.0254 / 0.45));
  CHECK(cmu.metres_per_unit == Approx(0.056444).epsilon(1e-4));
  CHECK(cmu.skeleton.offsets[2].y() == Approx(10 / 0.45 * 0.0254));
  // Root translation uses the same factor.
  const Clip c = amc_from(cmu, io_samples::kAmc);
  CHECK((c.frames[0].root - Eigen::Vector3d(1, 2, 3) * (0.0254 / 0.45)).norm() < 1e-12);
}

TEST_CASE("ASF rotation: local = C * M * C^-1, C from axis, M in dof order", "[io][asf]") {
  const asf::Asf a = asf_from(io_samples::kAsf);
  const Clip c = amc_from(a, io_samples::kAmc, 60.0);
  REQUIRE(c.frame_count() == 2);
  CHECK(c.fps == 60.0);
  CHECK(c.name == "test");
  // Bone a: axis 0 0 90 => C = Rz(90); dof rx 90 => M = Rx(90); C*M*C^-1 is 90 deg about C*x = +y.
  CHECK(same_rotation(c.frames[0].local[1], ry(90)));
  // Bone b: dof "rz rx" = 30 40 => rz applied first: M = Rx(40) * Rz(30); C = identity.
  CHECK(same_rotation(c.frames[0].local[2], rx(40) * rz(30)));
  CHECK(!same_rotation(c.frames[0].local[2], rz(30) * rx(40), 1e-6));
  // Root: axis XYZ => Rz*Ry*Rx; frame 2 has rz = 10.
  CHECK(same_rotation(c.frames[1].local[0], rz(10)));
  CHECK(c.frames[0].root.x() == Approx(0.0254));
  CHECK(c.frames[1].root.x() == Approx(1.5 * 0.0254));
  // Bones without dofs keep the rest rotation.
  CHECK(same_rotation(c.frames[0].local[3], Eigen::Quaterniond::Identity()));
  // Global position of b's start after a's rotation by Ry(90): a's bone is along +y, unchanged by
  // a rotation about y; b's tip (along +x) turns to -z.
  std::vector<Eigen::Vector3d> p(4);
  std::vector<Eigen::Quaterniond> q(4);
  Pose pose = c.frames[0];
  pose.local[2] = Eigen::Quaterniond::Identity();
  forward_kinematics(c.skeleton, pose, p.data(), q.data());
  CHECK((p[2] - (pose.root + Eigen::Vector3d(0, 10 * 0.0254, 0))).norm() < 1e-12);
  const Eigen::Vector3d tip_b = tip_position(c.skeleton, 2, p.data(), q.data());
  CHECK((tip_b - p[2] - Eigen::Vector3d(0, 0, -5 * 0.0254)).norm() < 1e-12);
}

TEST_CASE("ASF axis order and root order/axis permutations", "[io][asf]") {
  // axis "30 0 90 ZYX": Z applied first => C = Rx(30) * Ry(0) * Rz(90).
  asf::Asf a = asf_from(replace_once(io_samples::kAsf, "axis 0 0 90  XYZ", "axis 30 0 90 ZYX"));
  CHECK(a.bones[1].axis_order == "ZYX");
  CHECK(same_rotation(a.axis_rotation[1], rx(30) * rz(90)));
  CHECK(same_rotation(asf::euler_rotation(Eigen::Vector3d(0.1, 0.2, 0.3), "XYZ"),
                      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())) *
                          Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY())) *
                          Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))));

  // Root channels in another order, rotations composed in the root's axis order (ZYX: Z first).
  std::string s = replace_once(io_samples::kAsf, "order TX TY TZ RX RY RZ", "order RX RY RZ TX TY TZ");
  s = replace_once(s, "   axis XYZ\n", "   axis ZYX\n");
  a = asf_from(s);
  CHECK(a.bones[0].axis_order == "ZYX");
  std::string m = replace_once(io_samples::kAmc, "root 1 2 3 0 0 0", "root 10 20 30 1 2 3");
  const Clip c = amc_from(a, m);
  CHECK((c.frames[0].root - Eigen::Vector3d(1, 2, 3) * 0.0254).norm() < 1e-12);
  CHECK(same_rotation(c.frames[0].local[0], rx(10) * ry(20) * rz(30)));

  // Root with a subset of channels: missing translation axes keep :root position.
  s = replace_once(io_samples::kAsf, "order TX TY TZ RX RY RZ", "order TY RY");
  s = replace_once(s, "position 0 0 0", "position 4 5 6");
  a = asf_from(s);
  CHECK(a.channel_count == 2 + 1 + 2);
  CHECK((a.skeleton.offsets[0] - Eigen::Vector3d(4, 5, 6) * 0.0254).norm() < 1e-12);
  const Clip d = amc_from(a, "1\nroot 7 90\na 0\nb 0 0\n");
  CHECK((d.frames[0].root - Eigen::Vector3d(4, 7, 6) * 0.0254).norm() < 1e-12);
  CHECK(same_rotation(d.frames[0].local[0], ry(90)));

  // Root orientation: rest frame rotated; world-aligned rotation is C * M * C^-1.
  s = replace_once(io_samples::kAsf, "orientation 0 0 0", "orientation 0 90 0");
  a = asf_from(s);
  const Clip e = amc_from(a, "1\nroot 0 0 0 30 0 0\na 0\nb 0 0\n");
  CHECK(same_rotation(e.frames[0].local[0], ry(90) * rx(30) * ry(-90)));
}

TEST_CASE("ASF radians: angle rad and AMC :RADIANS", "[io][asf]") {
  std::string s = replace_once(io_samples::kAsf, "angle deg", "angle rad");
  s = replace_once(s, "axis 0 0 90  XYZ", "axis 0 0 1.5707963267948966 XYZ");
  s = replace_once(s, "limits (-10.0 10.0)", "limits (-0.1 0.1)");
  const asf::Asf a = asf_from(s);
  CHECK_FALSE(a.units.degrees);
  CHECK(a.bones[2].limits[0].second == Approx(0.1));
  const Clip c = amc_from(a, "1\nroot 0 0 0 0 0 0\na 1.5707963267948966\nb 0 0\n");
  CHECK(same_rotation(c.frames[0].local[1], ry(90)));
  // An AMC :DEGREES header overrides the ASF unit for the motion values.
  const Clip d = amc_from(a, ":DEGREES\n1\nroot 0 0 0 0 0 0\na 90\nb 0 0\n");
  CHECK(same_rotation(d.frames[0].local[1], ry(90)));
  // And :RADIANS with a degrees ASF.
  const asf::Asf deg = asf_from(io_samples::kAsf);
  const Clip r = amc_from(deg, ":RADIANS\n1\nroot 0 0 0 0 0 0\na 1.5707963267948966\nb 0 0\n");
  CHECK(same_rotation(r.frames[0].local[1], ry(90)));
}

TEST_CASE("ASF dof subsets with translations and bone stretch are read", "[io][asf]") {
  std::string s = replace_once(io_samples::kAsf, "    dof rz rx\n    limits (-10.0 10.0)\n           (-20.0 20.0)\n",
                          "    dof tx ty rz l\n    limits (-1 1) (-1 1)\n      (-inf inf)\n      (0 2)\n");
  const asf::Asf a = asf_from(s);
  REQUIRE(a.bones[2].dofs.size() == 4);
  CHECK(a.bones[2].limits[2].first == -std::numeric_limits<double>::infinity());
  std::istringstream in("1\nroot 0 0 0 0 0 0\na 0\nb 0.5 0.25 90 1.5\n");
  const std::string buf(std::istreambuf_iterator<char>(in), {});
  const asf::AmcMotion m = asf::parse_amc_values(a, buf, "t.amc");
  REQUIRE(m.frames.size() == 1);
  CHECK(m.frames[0][static_cast<std::size_t>(a.bones[2].channel) + 3] == 1.5);
  const Clip c = asf::to_clip(a, m, 120, "t");
  CHECK(same_rotation(c.frames[0].local[2], rz(90)));  // translations do not reach the Pose
}

TEST_CASE("ASF limits on one line, spread over lines, and bones without limits", "[io][asf]") {
  const std::string s = replace_once(io_samples::kAsf, "    limits (-10.0 10.0)\n           (-20.0 20.0)\n",
                                "    limits (-10.0 10.0) ( -20 20 )\n");
  const asf::Asf a = asf_from(s);
  REQUIRE(a.bones[2].limits.size() == 2);
  CHECK(a.bones[2].limits[1].first == Approx(-20 * kDeg));
  const asf::Asf b = asf_from(replace_once(io_samples::kAsf, "    limits (-180.0 180.0)\n", ""));
  CHECK(b.bones[1].limits.empty());
}

TEST_CASE("ASF/AMC accept CRLF, tabs, comments and a byte-order mark", "[io][asf]") {
  const asf::Asf lf = asf_from(io_samples::kAsf);
  std::string t = io_samples::kAsf;
  for (auto& ch : t)
    if (ch == ' ') ch = '\t';
  const asf::Asf crlf = asf_from("\xEF\xBB\xBF" + to_crlf(t));
  REQUIRE(crlf.skeleton.size() == lf.skeleton.size());
  for (int j = 0; j < lf.skeleton.size(); ++j) {
    CHECK(crlf.skeleton.names[j] == lf.skeleton.names[j]);
    CHECK((crlf.skeleton.offsets[j] - lf.skeleton.offsets[j]).norm() == 0.0);
  }
  const Clip a = amc_from(lf, io_samples::kAmc);
  const Clip b = amc_from(crlf, to_crlf("# comment line\n" + io_samples::kAmc));
  REQUIRE(b.frame_count() == 2);
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < 4; ++j) CHECK(same_rotation(a.frames[f].local[j], b.frames[f].local[j]));
}

TEST_CASE("AMC: bone lines in any order, without :FULLY-SPECIFIED missing bones hold", "[io][asf]") {
  const asf::Asf a = asf_from(io_samples::kAsf);
  const Clip c = amc_from(a, "1\nb 30 40\na 90\nroot 1 2 3 0 0 0\n2\nroot 1 2 3 0 0 0\n");
  REQUIRE(c.frame_count() == 2);
  CHECK(same_rotation(c.frames[1].local[1], ry(90)));
  CHECK(same_rotation(c.frames[1].local[2], rx(40) * rz(30)));
  // Bones without dofs may appear with no values.
  const Clip d = amc_from(a, ":FULLY-SPECIFIED\n1\nroot 1 2 3 0 0 0\na 90\nb 30 40\nc\n");
  CHECK(d.frame_count() == 1);
  // Frame numbers may start anywhere but must be consecutive.
  const Clip e = amc_from(a, "0\nroot 1 2 3 0 0 0\na 90\nb 30 40\n1\nroot 1 2 3 0 0 0\na 90\nb 30 40\n");
  CHECK(e.frame_count() == 2);
}

TEST_CASE("ASF files from disk: read_asf / read_amc name the file in errors", "[io][asf]") {
  CHECK_THROWS_WITH(asf::read_asf("/nonexistent/x.asf"), Catch::Contains("/nonexistent/x.asf") && Catch::Contains("cannot open"));
  const asf::Asf a = asf_from(io_samples::kAsf);
  CHECK_THROWS_AS(asf::read_amc(a, "/nonexistent/x.amc"), Error);
  CHECK_THROWS_WITH(asf::read_asf("/"), Catch::Contains("directory"));
}
