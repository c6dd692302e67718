// puppetry::gltf — a Clip as glTF 2.0 binary (.glb, Khronos glTF 2.0 specification: nodes, skins,
// animations) and as VRM animation (.vrma: the VRMC_vrm_animation 1.0 extension), written with
// Debian's TinyGLTF (libtinygltf-dev, linked as puppetry::gltf).
//
// What a .glb holds (see docs/gltf.md):
//   * one node per joint, node index = joint index, named as the joint, translation = the rest
//     offset (the skeleton's rest frames are world-aligned, so no rest rotation), joint 0 the root;
//   * a skin over those nodes and a generated mesh (a box along every bone with a length, rigidly
//     weighted to its joint) so viewers show a body; inverse bind matrices from the rest pose;
//   * one animation: a rotation channel per joint and a translation channel on the root (root
//     motion), one key per clip frame at the clip's rate, linear interpolation.
// A .vrma holds the humanoid part of the same motion (joints collapsed to the VRM humanoid bones
// of include/puppetry/core/humanoid.hpp, named as VRM names them, rotations folded so each bone's
// world rotation is the character's), no mesh, translation on hips only, and the
// VRMC_vrm_animation extension mapping the bones to their nodes.
#pragma once

#include <puppetry/core/clip.hpp>
#include <puppetry/core/humanoid.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace puppetry::gltf {

/// What write_glb puts in the file.
struct Options {
  bool mesh = true;               ///< the generated box body + skin
  std::string generator = "puppetry";
};

namespace detail {

/// Appends raw bytes to buffer 0 as a new bufferView (4-byte aligned) and an accessor on it.
inline int add_accessor(tinygltf::Model& m, const void* data, std::size_t bytes, int component, int type,
                        std::size_t count, int target, std::vector<double> min = {}, std::vector<double> max = {}) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m.bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
  a.byteOffset = 0;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

inline void check_clip(const Clip& c, const std::string& what) {
  c.validate();
  if (c.frame_count() == 0) throw Error(what + ": clip '" + c.name + "' has no frames");
}

/// Rest-pose world positions (identity rotations).
inline std::vector<Eigen::Vector3d> rest_positions(const Skeleton& s) { return global_positions(s, Pose::rest(s)); }

/// The generated body: a box along each bone with a length, weighted 1.0 to its joint.
inline void add_body(tinygltf::Model& m, const Skeleton& s, int mesh_node, int skin) {
  const auto rest = rest_positions(s);
  std::vector<float> pos, nrm;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  std::vector<std::uint32_t> idx;
  for (int j = 0; j < s.size(); ++j) {
    const Eigen::Vector3d tip = s.tips[static_cast<std::size_t>(j)];
    const double len = tip.norm();
    if (len < 1e-3) continue;
    const Eigen::Vector3d d = tip / len;
    Eigen::Vector3d u = std::abs(d.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    Eigen::Vector3d a = u.cross(d).normalized(), b = d.cross(a);
    const double h = std::clamp(0.12 * len, 0.015, 0.05);  // half thickness
    const Eigen::Vector3d o = rest[static_cast<std::size_t>(j)];
    // Six faces, each with its normal and two in-plane axes; along d the box spans [0, tip].
    const Eigen::Vector3d axes[3] = {d, a, b};
    for (int ax = 0; ax < 3; ++ax)
      for (double sg : {-1.0, 1.0}) {
        const Eigen::Vector3d n = sg * axes[ax];
        const Eigen::Vector3d e1 = axes[(ax + 1) % 3], e2 = axes[(ax + 2) % 3];
        const std::uint32_t base = static_cast<std::uint32_t>(pos.size() / 3);
        auto corner = [&](double s1, double s2) {
          // Extent along d is [0, len]; along a and b, [-h, h].
          auto along = [&](const Eigen::Vector3d& axis, double sgn) -> Eigen::Vector3d {
            if (axis.isApprox(d)) return sgn > 0 ? tip : Eigen::Vector3d::Zero();
            return sgn * h * axis;
          };
          const Eigen::Vector3d p = o + along(axes[ax], sg) + along(e1, s1) + along(e2, s2);
          for (int k = 0; k < 3; ++k) {
            pos.push_back(static_cast<float>(p[k]));
            nrm.push_back(static_cast<float>(n[k]));
          }
          joints.insert(joints.end(), {static_cast<std::uint16_t>(j), 0, 0, 0});
          weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
        };
        corner(-1, -1);
        corner(1, -1);
        corner(1, 1);
        corner(-1, 1);
        // Counter-clockwise seen from outside: e1 x e2 = axes[ax] points along +n when sg > 0.
        if (sg > 0) idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        else idx.insert(idx.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
  }
  if (pos.empty()) return;
  std::vector<double> lo(3, std::numeric_limits<double>::max()), hi(3, std::numeric_limits<double>::lowest());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], static_cast<double>(pos[i]));
    hi[i % 3] = std::max(hi[i % 3], static_cast<double>(pos[i]));
  }
  const std::size_t nv = pos.size() / 3;
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = add_accessor(m, pos.data(), pos.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv,
                                             TINYGLTF_TARGET_ARRAY_BUFFER, lo, hi);
  prim.attributes["NORMAL"] = add_accessor(m, nrm.data(), nrm.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv,
                                           TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["JOINTS_0"] = add_accessor(m, joints.data(), joints.size() * 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                             TINYGLTF_TYPE_VEC4, nv, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["WEIGHTS_0"] = add_accessor(m, weights.data(), weights.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                              TINYGLTF_TYPE_VEC4, nv, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.indices = add_accessor(m, idx.data(), idx.size() * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                              idx.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Material mat;
  mat.name = "puppetry body";
  mat.pbrMetallicRoughness.baseColorFactor = {0.75, 0.62, 0.45, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  m.materials.push_back(mat);
  prim.material = static_cast<int>(m.materials.size()) - 1;
  tinygltf::Mesh mesh;
  mesh.name = "body";
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  m.nodes[static_cast<std::size_t>(mesh_node)].mesh = static_cast<int>(m.meshes.size()) - 1;
  m.nodes[static_cast<std::size_t>(mesh_node)].skin = skin;
}

/// Nodes (index = joint), rotation channels per joint, translation on joint 0.
inline void add_skeleton_and_animation(tinygltf::Model& m, const Clip& c) {
  const Skeleton& s = c.skeleton;
  const int n = s.size();
  for (int j = 0; j < n; ++j) {
    tinygltf::Node node;
    node.name = s.names[static_cast<std::size_t>(j)];
    // The node's own transform is the rest pose (identity rotation; VRMA requires the T-pose there).
    const Eigen::Vector3d t = s.offsets[static_cast<std::size_t>(j)];
    if (!t.isZero(0)) node.translation = {t.x(), t.y(), t.z()};
    for (int k : s.children(j)) node.children.push_back(k);
    m.nodes.push_back(node);
  }
  const std::size_t frames = static_cast<std::size_t>(c.frame_count());
  std::vector<float> times(frames);
  for (std::size_t k = 0; k < frames; ++k) times[k] = static_cast<float>(static_cast<double>(k) / c.fps);
  const int input = add_accessor(m, times.data(), frames * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, frames, 0,
                                 {times.front()}, {times.back()});
  tinygltf::Animation anim;
  anim.name = c.name.empty() ? "clip" : c.name;
  auto channel = [&](int node, const char* path, int output) {
    tinygltf::AnimationSampler smp;
    smp.input = input;
    smp.output = output;
    smp.interpolation = "LINEAR";
    anim.samplers.push_back(smp);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = node;
    ch.target_path = path;
    anim.channels.push_back(ch);
  };
  std::vector<float> tr(frames * 3);
  for (std::size_t k = 0; k < frames; ++k)
    for (int i = 0; i < 3; ++i) tr[k * 3 + static_cast<std::size_t>(i)] = static_cast<float>(c.frames[k].root[i]);
  channel(0, "translation", add_accessor(m, tr.data(), tr.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, frames, 0));
  std::vector<float> rot(frames * 4);
  for (int j = 0; j < n; ++j) {
    Eigen::Quaterniond prev = Eigen::Quaterniond::Identity();
    for (std::size_t k = 0; k < frames; ++k) {
      Eigen::Quaterniond q = c.frames[k].local[static_cast<std::size_t>(j)].normalized();
      if (k > 0 && prev.dot(q) < 0) q.coeffs() = -q.coeffs();  // shortest path between keys
      prev = q;
      const double v[4] = {q.x(), q.y(), q.z(), q.w()};
      for (int i = 0; i < 4; ++i) rot[k * 4 + static_cast<std::size_t>(i)] = static_cast<float>(v[i]);
    }
    channel(j, "rotation", add_accessor(m, rot.data(), rot.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, frames, 0));
  }
  m.animations.push_back(anim);
}

inline tinygltf::Model empty_model(const std::string& generator) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = generator;
  m.buffers.emplace_back();
  return m;
}

inline void save(const tinygltf::Model& m, const std::string& path) {
  tinygltf::TinyGLTF io;
  if (!io.WriteGltfSceneToFile(&m, path, false, true, false, true)) throw Error(path + ": cannot write the glTF file");
}

}  // namespace detail

/// The glTF model of a clip (see the header comment). Throws puppetry::Error on an invalid clip.
inline tinygltf::Model to_model(const Clip& clip, const Options& o = {}) {
  detail::check_clip(clip, "glTF export");
  tinygltf::Model m = detail::empty_model(o.generator);
  detail::add_skeleton_and_animation(m, clip);
  const Skeleton& s = clip.skeleton;
  tinygltf::Scene scene;
  scene.name = clip.name;
  scene.nodes.push_back(0);
  if (o.mesh) {
    // Skin: joint i = node i; inverse bind matrix = translation by minus the rest position.
    const auto rest = detail::rest_positions(s);
    std::vector<float> ibm(static_cast<std::size_t>(s.size()) * 16, 0.0f);
    for (int j = 0; j < s.size(); ++j) {
      float* mtx = &ibm[static_cast<std::size_t>(j) * 16];  // column-major
      mtx[0] = mtx[5] = mtx[10] = mtx[15] = 1.0f;
      for (int i = 0; i < 3; ++i) mtx[12 + i] = static_cast<float>(-rest[static_cast<std::size_t>(j)][i]);
    }
    tinygltf::Skin skin;
    skin.name = "skeleton";
    skin.skeleton = 0;
    for (int j = 0; j < s.size(); ++j) skin.joints.push_back(j);
    skin.inverseBindMatrices = detail::add_accessor(m, ibm.data(), ibm.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                    TINYGLTF_TYPE_MAT4, static_cast<std::size_t>(s.size()), 0);
    m.skins.push_back(skin);
    tinygltf::Node body;
    body.name = "body";
    m.nodes.push_back(body);
    const int body_node = static_cast<int>(m.nodes.size()) - 1;
    detail::add_body(m, s, body_node, 0);
    scene.nodes.push_back(body_node);
  }
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

/// Writes `clip` as a binary glTF (.glb).
inline void write_glb(const std::string& path, const Clip& clip, const Options& o = {}) {
  detail::save(to_model(clip, o), path);
}

/// The clip reduced to the VRM humanoid bones: skeleton joint i = the i-th bone `map` has (names
/// are VRM bone names, parent = nearest mapped ancestor), each bone's world rotation and the
/// hips' world position kept; the rest pose stands on the floor (y = 0). `bones_out[i]` receives the HumanoidBone of joint i.
inline Clip humanoid_clip(const Clip& clip, const HumanoidMap& map, std::vector<HumanoidBone>* bones_out = nullptr) {
  detail::check_clip(clip, "humanoid clip");
  const Skeleton& s = clip.skeleton;
  const int hips = map[static_cast<int>(HumanoidBone::hips)];
  if (hips < 0) throw Error("humanoid clip: the map has no hips joint");
  // Mapped joints in skeleton order (parents first), each with its nearest mapped ancestor.
  std::vector<int> bone_of(static_cast<std::size_t>(s.size()), -1);
  for (int b = 0; b < kHumanoidBoneCount; ++b) {
    const int j = map[static_cast<std::size_t>(b)];
    if (j < 0) continue;
    if (j >= s.size()) throw Error("humanoid clip: bone '" + std::string(humanoid_bone_name(static_cast<HumanoidBone>(b))) + "' maps to joint " + std::to_string(j) + " of " + std::to_string(s.size()));
    if (bone_of[static_cast<std::size_t>(j)] >= 0)
      throw Error("humanoid clip: joint '" + s.names[static_cast<std::size_t>(j)] + "' plays two humanoid bones");
    bone_of[static_cast<std::size_t>(j)] = b;
  }
  std::vector<int> joints, new_index(static_cast<std::size_t>(s.size()), -1), new_parent;
  for (int j = 0; j < s.size(); ++j) {
    if (bone_of[static_cast<std::size_t>(j)] < 0) continue;
    int a = s.parents[static_cast<std::size_t>(j)];
    while (a >= 0 && new_index[static_cast<std::size_t>(a)] < 0) a = s.parents[static_cast<std::size_t>(a)];
    if (a < 0 && j != hips)
      throw Error("humanoid clip: joint '" + s.names[static_cast<std::size_t>(j)] + "' (humanoid bone '" +
                  humanoid_bone_name(static_cast<HumanoidBone>(bone_of[static_cast<std::size_t>(j)])) + "') is not below the hips joint '" +
                  s.names[static_cast<std::size_t>(hips)] + "'");
    new_index[static_cast<std::size_t>(j)] = static_cast<int>(joints.size());
    joints.push_back(j);
    new_parent.push_back(a < 0 ? -1 : new_index[static_cast<std::size_t>(a)]);
  }
  const auto rest = detail::rest_positions(s);
  // The rest hips stand on the floor: lifted so the lowest rest joint or bone tip is at y = 0
  // (VRM players scale the hips' translation by the avatar's hips height over this one).
  double lowest = std::numeric_limits<double>::max();
  for (int j = 0; j < s.size(); ++j)
    lowest = std::min({lowest, rest[static_cast<std::size_t>(j)].y(), rest[static_cast<std::size_t>(j)].y() + s.tips[static_cast<std::size_t>(j)].y()});
  const Eigen::Vector3d lift(0, -lowest, 0);
  Clip out;
  out.name = clip.name;
  out.fps = clip.fps;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const int j = joints[i];
    const int p = new_parent[i];
    const Eigen::Vector3d off = p < 0 ? Eigen::Vector3d(rest[static_cast<std::size_t>(j)] + lift) : Eigen::Vector3d(rest[static_cast<std::size_t>(j)] - rest[static_cast<std::size_t>(joints[static_cast<std::size_t>(p)])]);
    out.skeleton.add(humanoid_bone_name(static_cast<HumanoidBone>(bone_of[static_cast<std::size_t>(j)])), p, off);
    if (bones_out) bones_out->push_back(static_cast<HumanoidBone>(bone_of[static_cast<std::size_t>(j)]));
  }
  // Tips: toward the first child, so the reduced skeleton draws like the original.
  for (int i = 0; i < out.skeleton.size(); ++i) {
    const auto kids = out.skeleton.children(i);
    if (!kids.empty()) out.skeleton.tips[static_cast<std::size_t>(i)] = out.skeleton.offsets[static_cast<std::size_t>(kids[0])];
  }
  std::vector<Eigen::Vector3d> P(static_cast<std::size_t>(s.size()));
  std::vector<Eigen::Quaterniond> Q(static_cast<std::size_t>(s.size()));
  for (const Pose& f : clip.frames) {
    forward_kinematics(s, f, P.data(), Q.data());
    Pose g(out.skeleton.size());
    g.root = P[static_cast<std::size_t>(joints[0])];
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const int p = new_parent[i];
      const Eigen::Quaterniond w = Q[static_cast<std::size_t>(joints[i])];
      g.local[i] = (p < 0 ? w : Q[static_cast<std::size_t>(joints[static_cast<std::size_t>(p)])].conjugate() * w).normalized();
    }
    out.frames.push_back(g);
  }
  return out;
}

/// Throws puppetry::Error unless the rest pose is close to the VRM T-pose (VRMC_vrm-1.0 tpose.md:
/// facing +Z, arms straight out along +X (left) / -X (right), legs straight down), within `degrees`.
inline void check_vrm_t_pose(const Skeleton& s, const HumanoidMap& map, double degrees = 25.0) {
  const auto rest = detail::rest_positions(s);
  auto dir = [&](HumanoidBone a, HumanoidBone b) {
    return Eigen::Vector3d(rest[static_cast<std::size_t>(map[static_cast<int>(b)])] - rest[static_cast<std::size_t>(map[static_cast<int>(a)])]).normalized();
  };
  struct Want { HumanoidBone a, b; Eigen::Vector3d d; };
  const Want wants[] = {
      {HumanoidBone::leftUpperArm, HumanoidBone::leftHand, Eigen::Vector3d::UnitX()},
      {HumanoidBone::rightUpperArm, HumanoidBone::rightHand, -Eigen::Vector3d::UnitX()},
      {HumanoidBone::leftUpperLeg, HumanoidBone::leftFoot, -Eigen::Vector3d::UnitY()},
      {HumanoidBone::rightUpperLeg, HumanoidBone::rightFoot, -Eigen::Vector3d::UnitY()},
      {HumanoidBone::hips, HumanoidBone::head, Eigen::Vector3d::UnitY()},
  };
  for (const Want& w : wants) {
    const double deg = std::acos(std::clamp(dir(w.a, w.b).dot(w.d), -1.0, 1.0)) * 57.29577951308232;
    if (deg > degrees)
      throw Error(std::string("VRM animation: the rest pose is not a VRM T-pose: ") + humanoid_bone_name(w.a) + " -> " +
                  humanoid_bone_name(w.b) + " is " + std::to_string(deg) + " deg off its T-pose direction");
  }
}

/// The .vrma model: humanoid_clip(clip, map) as glTF without a mesh, translation on hips only, and
/// the VRMC_vrm_animation extension ("specVersion": "1.0", humanoid.humanBones.<bone>.node).
inline tinygltf::Model to_vrma_model(const Clip& clip, const HumanoidMap& map, const std::string& generator = "puppetry") {
  detail::check_clip(clip, "VRM animation export");
  check_vrm_t_pose(clip.skeleton, map);
  std::vector<HumanoidBone> bones;
  const Clip h = humanoid_clip(clip, map, &bones);
  tinygltf::Model m = detail::empty_model(generator);
  detail::add_skeleton_and_animation(m, h);
  tinygltf::Scene scene;
  scene.name = clip.name;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  tinygltf::Value::Object human_bones;
  for (std::size_t i = 0; i < bones.size(); ++i) {
    tinygltf::Value::Object node;
    node["node"] = tinygltf::Value(static_cast<int>(i));
    human_bones[humanoid_bone_name(bones[i])] = tinygltf::Value(node);
  }
  tinygltf::Value::Object humanoid;
  humanoid["humanBones"] = tinygltf::Value(human_bones);
  tinygltf::Value::Object ext;
  ext["specVersion"] = tinygltf::Value(std::string("1.0"));
  ext["humanoid"] = tinygltf::Value(humanoid);
  m.extensions["VRMC_vrm_animation"] = tinygltf::Value(ext);
  m.extensionsUsed.push_back("VRMC_vrm_animation");
  return m;
}

/// Writes `clip` as VRM animation (.vrma, a .glb) with the humanoid map of its detected convention.
inline void write_vrma(const std::string& path, const Clip& clip) {
  detail::save(to_vrma_model(clip, humanoid_bones(clip.skeleton)), path);
}

/// Writes `clip` as VRM animation with a given convention.
inline void write_vrma(const std::string& path, const Clip& clip, HumanoidConvention convention) {
  detail::save(to_vrma_model(clip, humanoid_bones(clip.skeleton, convention)), path);
}

/// A character's poses at `fps` as a clip (the puppet's run): the rest pose when there are none.
inline Clip poses_clip(const Skeleton& s, const std::vector<Pose>& poses, double fps, const std::string& name) {
  Clip c;
  c.name = name;
  c.skeleton = s;
  c.fps = fps;
  c.frames = poses;
  if (c.frames.empty()) c.frames.push_back(Pose::rest(s));
  return c;
}

}  // namespace puppetry::gltf
