// The adapters on the real CMU clips (../shared/data/cmu, skipped when absent): every indexed
// clip loads with the index's frame count, units and conventions give plausible bodies, an
// independent matrix implementation of the Acclaim formulas agrees with puppetry's FK, and
// AMC -> BVH -> read back keeps every joint within 1 mm on every frame.
#include <adapters/asf/clip_index.hpp>
#include <adapters/bvh/bvh.hpp>

#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/pose.hpp>

#include <catch2/catch.hpp>

#include "test_data.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

using namespace puppetry;

namespace {

std::vector<asf::IndexRow> index_rows() { return asf::read_clip_index((puppetry_test::cmu_dir() / "INDEX.tsv").string()); }

Eigen::Matrix3d axis_matrix(int a, double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::Unit(a)).toRotationMatrix(); }

/// The textbook Acclaim forward kinematics with full bone frames (not puppetry's world-aligned
/// frames): R_b = R_p * C_p^T * C_b * M_b, start_b = start_p + R_p * C_p^T * (dir_p * len_p).
std::vector<Eigen::Vector3d> acclaim_fk(const asf::Asf& a, const std::vector<double>& v) {
  const int n = a.skeleton.size();
  const double deg = asf::kPi / 180.0;
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(n)), C(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const asf::Bone& b = a.bones[static_cast<std::size_t>(j)];
    Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
    for (char o : b.axis_order) {
      const int ax = o == 'X' ? 0 : o == 'Y' ? 1 : 2;
      c = axis_matrix(ax, b.axis[ax]) * c;
    }
    C[static_cast<std::size_t>(j)] = c;
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    Eigen::Vector3d t = a.root_position * a.metres_per_unit;
    if (j == 0) {
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      for (std::size_t d = 0; d < b.dofs.size(); ++d) {
        const double x = v[static_cast<std::size_t>(b.channel) + d];
        if (asf::is_rotation(b.dofs[d])) r[asf::dof_axis(b.dofs[d])] = x * deg;
        else t[asf::dof_axis(b.dofs[d])] = x * a.metres_per_unit;
      }
      for (char o : b.axis_order) {
        const int ax = o == 'X' ? 0 : o == 'Y' ? 1 : 2;
        m = axis_matrix(ax, r[ax]) * m;
      }
      R[0] = c * m;
      p[0] = t;
      continue;
    }
    for (std::size_t d = 0; d < b.dofs.size(); ++d)
      if (asf::is_rotation(b.dofs[d])) m = axis_matrix(asf::dof_axis(b.dofs[d]), v[static_cast<std::size_t>(b.channel) + d] * deg) * m;
    const int par = a.skeleton.parents[j];
    const asf::Bone& pb = a.bones[static_cast<std::size_t>(par)];
    const Eigen::Matrix3d& Rp = R[static_cast<std::size_t>(par)];
    const Eigen::Matrix3d& Cp = C[static_cast<std::size_t>(par)];
    R[static_cast<std::size_t>(j)] = Rp * Cp.transpose() * c * m;
    p[static_cast<std::size_t>(j)] = p[static_cast<std::size_t>(par)] + Rp * Cp.transpose() * (pb.direction * pb.length * a.metres_per_unit);
  }
  return p;
}

}  // namespace

TEST_CASE("real CMU: every indexed clip loads with the index's frame count", "[io][data]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const auto rows = index_rows();
  CHECK(rows.size() == 47);
  asf::ClipLoader loader;
  int frames = 0;
  for (const auto& r : rows) {
    INFO(r.file);
    const Clip c = loader.load(r);  // throws when the count differs from the index
    CHECK(c.frame_count() == r.frames);
    CHECK(c.fps == 120.0);
    CHECK(c.skeleton.size() == 31);
    CHECK(c.skeleton.names == cmu_bone_names());
    CHECK(c.name == std::filesystem::path(r.file).stem().string());
    CHECK_NOTHROW(c.validate());
    CHECK_NOTHROW(cmu_map(c.skeleton));
    for (const auto& s : r.segments) CHECK(s.last <= r.frames);
    frames += c.frame_count();
  }
  WARN("CMU clips loaded: " << rows.size() << ", frames: " << frames);
}

TEST_CASE("real CMU: units conversion on a known bone (subject 16 lfemur)", "[io][data]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const asf::Asf a = asf::read_asf((puppetry_test::cmu_dir() / "16" / "16.asf").string());
  // 16.asf: `:units length 0.45`; lfemur: direction 0.34202 -0.939693 0, length 7.03469.
  CHECK(a.units.length == 0.45);
  CHECK(a.metres_per_unit == Approx(0.0254 / 0.45));
  const int femur = a.skeleton.at("lfemur"), tibia = a.skeleton.at("ltibia");
  const double metres = 7.03469 * (1.0 / 0.45) * 0.0254;  // 0.39707 m
  CHECK(metres == Approx(0.39707).epsilon(1e-4));
  CHECK(a.skeleton.tips[femur].norm() == Approx(metres).epsilon(1e-6));
  CHECK(a.skeleton.parents[tibia] == femur);
  CHECK((a.skeleton.offsets[tibia] - Eigen::Vector3d(0.34202, -0.939693, 0).normalized() * metres).norm() < 1e-9);
  // The ASF `axis 0 0 20 XYZ` of lfemur is Rz(20).
  CHECK(a.axis_rotation[femur].angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(20 * asf::kPi / 180, Eigen::Vector3d::UnitZ()))) < 1e-12);
  CHECK(a.skeleton.names.size() == 31);
}

TEST_CASE("real CMU: standing root height 0.8-1.2 m, feet near the floor, left/right limbs agree", "[io][data]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const auto rows = index_rows();
  asf::ClipLoader loader;
  std::map<std::string, std::vector<double>> standing;  // per subject: root heights on idle frames
  std::map<std::string, std::vector<double>> all;
  std::map<std::string, const asf::IndexRow*> first;
  for (const auto& r : rows) {
    const Clip c = loader.load(r);
    if (!first.count(r.subject)) first[r.subject] = &r;
    for (int f = 0; f < c.frame_count(); ++f) all[r.subject].push_back(c.frames[f].root.y());
    for (const auto& s : r.segments)
      if (s.cls == "idle")
        for (int f = s.first; f <= s.last; ++f) standing[r.subject].push_back(c.frames[f - 1].root.y());
    // Feet: the lowest toe tip over the clip is within a few cm of the floor (y = 0).
    double lowest = 1e9;
    const int lt = c.skeleton.at("ltoes"), rt = c.skeleton.at("rtoes");
    std::vector<Eigen::Vector3d> p(31);
    std::vector<Eigen::Quaterniond> q(31);
    for (int f = 0; f < c.frame_count(); f += 4) {
      forward_kinematics(c.skeleton, c.frames[f], p.data(), q.data());
      lowest = std::min({lowest, tip_position(c.skeleton, lt, p.data(), q.data()).y(), tip_position(c.skeleton, rt, p.data(), q.data()).y()});
    }
    INFO(r.file << " lowest toe " << lowest);
    CHECK(lowest > -0.05);
    CHECK(lowest < 0.15);
  }
  CHECK(first.size() == 6);
  for (auto& [subject, heights] : all) {
    std::vector<double>& h = standing[subject].empty() ? heights : standing[subject];
    std::nth_element(h.begin(), h.begin() + static_cast<long>(h.size() / 2), h.end());
    const double median = h[h.size() / 2];
    INFO("subject " << subject << " standing root height " << median << " m (" << (standing[subject].empty() ? "all frames" : "idle segments") << ")");
    CHECK(median > 0.8);
    CHECK(median < 1.2);
    WARN("subject " << subject << ": standing root height " << median << " m");
    // Left/right limbs agree within 5 %: rest-pose distances pelvis -> ankle (hipjoint, femur,
    // tibia) and thorax -> wrist (clavicle, humerus, radius). Single bones are reported only: the
    // CMU calibration splits a limb between its bones differently on the two sides (subject 13's
    // humerus 5.40 vs 6.11 units, clavicle 3.73 vs 3.28, while the arm chains differ by 1.5 %).
    const asf::Asf& a = loader.skeleton(*first[subject]);
    const auto rest = global_positions(a.skeleton, Pose::rest(a.skeleton));
    auto dist = [&](const char* from, const char* to) {
      return (rest[static_cast<std::size_t>(a.skeleton.at(to))] - rest[static_cast<std::size_t>(a.skeleton.at(from))]).norm();
    };
    const double leg_l = dist("lhipjoint", "lfoot"), leg_r = dist("rhipjoint", "rfoot");
    const double arm_l = dist("lclavicle", "lwrist"), arm_r = dist("rclavicle", "rwrist");
    INFO(subject << " legs " << leg_l << " / " << leg_r << " m, arms " << arm_l << " / " << arm_r << " m");
    CHECK(std::abs(leg_l - leg_r) <= 0.05 * std::max(leg_l, leg_r));
    CHECK(std::abs(arm_l - arm_r) <= 0.05 * std::max(arm_l, arm_r));
    CHECK(leg_l > 0.7);
    CHECK(leg_l < 1.1);
    int pairs = 0;
    double worst = 0;
    std::string worst_bone;
    for (int j = 0; j < a.skeleton.size(); ++j) {
      const std::string& n = a.skeleton.names[j];
      if (n.empty() || n[0] != 'l') continue;
      const int k = a.skeleton.find("r" + n.substr(1));
      if (k < 0) continue;
      const double l = a.skeleton.tips[j].norm(), rr = a.skeleton.tips[k].norm();
      const double d = std::abs(l - rr) / std::max(l, rr);
      if (d > worst) worst = d, worst_bone = n.substr(1);
      ++pairs;
    }
    WARN("subject " << subject << ": left/right legs differ by " << 100 * std::abs(leg_l - leg_r) / std::max(leg_l, leg_r)
                    << " %, arms by " << 100 * std::abs(arm_l - arm_r) / std::max(arm_l, arm_r)
                    << " %; most asymmetric single bone: " << worst_bone << " " << 100 * worst << " %");
    CHECK(pairs == 12);  // hipjoint femur tibia foot toes clavicle humerus radius wrist hand fingers thumb
  }
}

TEST_CASE("real CMU: puppetry FK equals the textbook Acclaim formulas", "[io][data]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const auto rows = index_rows();
  double worst = 0;
  std::map<std::string, bool> done;
  for (const auto& r : rows) {
    if (done[r.subject]) continue;  // one clip per subject
    done[r.subject] = true;
    const asf::Asf a = asf::read_asf(r.asf_path);
    const std::string buf = text::read_file(r.path);
    const asf::AmcMotion m = asf::parse_amc_values(a, buf, r.path);
    const Clip c = asf::to_clip(a, m, 120, "x");
    for (std::size_t f = 0; f < m.frames.size(); f += 7) {
      const auto ref = acclaim_fk(a, m.frames[f]);
      const auto got = global_positions(c.skeleton, c.frames[f]);
      for (int j = 0; j < a.skeleton.size(); ++j) worst = std::max(worst, (ref[static_cast<std::size_t>(j)] - got[static_cast<std::size_t>(j)]).norm());
    }
  }
  CHECK(done.size() == 6);
  CHECK(worst < 1e-9);
  WARN("puppetry FK vs textbook Acclaim FK, worst joint difference: " << worst << " m");
}

TEST_CASE("real CMU: AMC -> BVH -> read back keeps every joint within 1 mm on every frame", "[io][data][bvh]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const auto rows = index_rows();
  asf::ClipLoader loader;
  const auto dir = std::filesystem::temp_directory_path() / "puppetry_test_roundtrip";
  std::filesystem::create_directories(dir);
  double worst = 0;
  int clips = 0;
  long frames = 0;
  for (const auto& r : rows) {
    const Clip c = loader.load(r);
    Clip b;
    if (clips < 3) {  // through files for three clips, through memory for the rest
      const std::string path = (dir / (c.name + ".bvh")).string();
      bvh::write_bvh(path, c);
      b = bvh::read_bvh(path);
      CHECK(b.name == c.name);
    } else {
      std::ostringstream o;
      bvh::write_bvh(o, c);
      b = bvh::parse_bvh_text(o.str(), c.name + ".bvh").clip;
    }
    INFO(r.file);
    REQUIRE(b.frame_count() == c.frame_count());
    REQUIRE(b.skeleton.size() == c.skeleton.size());
    CHECK(b.fps == c.fps);
    std::vector<int> map(31);
    for (int j = 0; j < 31; ++j) map[j] = b.skeleton.at(c.skeleton.names[j]);
    std::vector<Eigen::Vector3d> pa(31), pb(31);
    std::vector<Eigen::Quaterniond> qa(31), qb(31);
    double clip_worst = 0;
    for (int f = 0; f < c.frame_count(); ++f) {
      forward_kinematics(c.skeleton, c.frames[f], pa.data(), qa.data());
      forward_kinematics(b.skeleton, b.frames[f], pb.data(), qb.data());
      for (int j = 0; j < 31; ++j) {
        const int k = map[j];
        clip_worst = std::max(clip_worst, (pa[j] - pb[k]).norm());
        clip_worst = std::max(clip_worst, (tip_position(c.skeleton, j, pa.data(), qa.data()) - tip_position(b.skeleton, k, pb.data(), qb.data())).norm());
      }
    }
    CHECK(clip_worst < 1e-3);
    worst = std::max(worst, clip_worst);
    ++clips;
    frames += c.frame_count();
  }
  std::filesystem::remove_all(dir);
  CHECK(clips >= 3);
  WARN("AMC->BVH->read round trip: " << clips << " clips, " << frames << " frames, worst joint/tip error " << worst << " m");
}
