// puppetry::gltf — an engine rig (control/rig_binding.hpp: EngineRig) as a glTF 2.0 binary file
// and back (Khronos glTF 2.0 specification, sect. 3.5 nodes and hierarchy, 3.7 skins): what an
// engine imports as a character's skeleton, and what puppetry reads from an engine's character.
//
// What write_rig_glb puts in the file (see docs/rigs.md):
//   * one node per rig joint, node index = joint index, named as the joint (the convention's
//     spelling: `mixamorig:Hips`, `leftUpperArm`, `spine_01`), `translation` = the rest local
//     translation and `rotation` = the rest local rotation (the convention's rest pose and bone
//     axes), children from the rig's parents; the rig's roots are the scene's nodes;
//   * a skin over all joint nodes (inverse bind matrices = the inverse rest world transforms,
//     skeleton = the first root) and a generated body (a box along every bone, rigidly weighted to
//     its joint, built in the rest pose) on a node `body`, so an importer shows the rig.
// read_rig_glb reads the first skin's joints back as an EngineRig: parents = the nearest joint
// ancestor, rest transforms from the nodes' TRS or matrix (nodes between joints and above the
// skin's root folded in; a uniform scale, e.g. an exporter's 0.01 armature, applied to the
// positions). Malformed input (no skin, a node with two parents, a cycle, non-finite or sheared
// transforms, repeated names) is a puppetry::Error naming the file and the node.
#pragma once

#include <adapters/gltf/gltf.hpp>

#include <puppetry/control/rig_binding.hpp>
#include <puppetry/core/skeleton.hpp>

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

namespace puppetry::gltf {

/// What write_rig_glb puts in the file.
struct RigFileOptions {
  bool mesh = true;  ///< the generated box body on the skin
  std::string generator = "puppetry";
  std::string name;  ///< scene name ("" -> "rig")
};

namespace detail {

/// A node's name for errors: 'name' (node N).
inline std::string node_label(const tinygltf::Model& m, int i) {
  const std::string& n = m.nodes[static_cast<std::size_t>(i)].name;
  return (n.empty() ? std::string("(unnamed)") : "'" + n + "'") + " (node " + std::to_string(i) + ")";
}

/// A node's local transform (TRS or matrix) as an affine map; throws naming the node when a
/// value is non-finite, an array has the wrong size or the rotation is not a unit quaternion.
inline Eigen::Affine3d node_local(const tinygltf::Model& m, int i, const std::string& source) {
  const tinygltf::Node& n = m.nodes[static_cast<std::size_t>(i)];
  auto fail = [&](const std::string& what) { throw Error(source + ": node " + node_label(m, i) + ": " + what); };
  auto finite = [&](const std::vector<double>& v, std::size_t size, const char* what) {
    if (v.empty()) return false;
    if (v.size() != size) fail(std::string(what) + " has " + std::to_string(v.size()) + " values, not " + std::to_string(size));
    for (double x : v)
      if (!std::isfinite(x)) fail(std::string("non-finite ") + what);
    return true;
  };
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  if (finite(n.matrix, 16, "matrix")) {
    Eigen::Matrix4d mm;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) mm(r, c) = n.matrix[static_cast<std::size_t>(c * 4 + r)];  // column-major
    if ((mm.row(3).transpose() - Eigen::Vector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) fail("matrix is not affine (last row not 0 0 0 1)");
    a.matrix() = mm;
    return a;
  }
  if (finite(n.translation, 3, "translation")) a.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (finite(n.rotation, 4, "rotation")) {
    const Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF: x y z w
    if (std::abs(q.norm() - 1.0) > 1e-3) fail("rotation is not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
    a.rotate(q.normalized());
  }
  if (finite(n.scale, 3, "scale")) a.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return a;
}

}  // namespace detail

/// The glTF model of `rig` (see the header comment). Throws puppetry::Error on an invalid rig.
inline tinygltf::Model rig_model(const EngineRig& rig, const RigFileOptions& o = {}) {
  rig.validate();
  tinygltf::Model m = detail::empty_model(o.generator);
  const int n = rig.size();
  for (int j = 0; j < n; ++j) {
    tinygltf::Node node;
    node.name = rig.names[static_cast<std::size_t>(j)];
    const Eigen::Vector3d& t = rig.rest_translation[static_cast<std::size_t>(j)];
    if (!t.isZero(0)) node.translation = {t.x(), t.y(), t.z()};
    Eigen::Quaterniond q = rig.rest_rotation[static_cast<std::size_t>(j)].normalized();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    if (q.vec().squaredNorm() > 0) node.rotation = {q.x(), q.y(), q.z(), q.w()};
    for (int k = j + 1; k < n; ++k)
      if (rig.parents[static_cast<std::size_t>(k)] == j) node.children.push_back(k);
    m.nodes.push_back(node);
  }
  tinygltf::Scene scene;
  scene.name = o.name.empty() ? "rig" : o.name;
  for (int j = 0; j < n; ++j)
    if (rig.parents[static_cast<std::size_t>(j)] < 0) scene.nodes.push_back(j);
  // Skin: every joint; inverse bind matrix = inverse rest world transform (column-major floats).
  std::vector<Eigen::Vector3d> wp;
  std::vector<Eigen::Quaterniond> wq;
  rig.rest_world(wp, wq);
  std::vector<float> ibm(static_cast<std::size_t>(n) * 16, 0.0f);
  for (int j = 0; j < n; ++j) {
    Eigen::Affine3d w = Eigen::Affine3d::Identity();
    w.translate(wp[static_cast<std::size_t>(j)]);
    w.rotate(wq[static_cast<std::size_t>(j)]);
    const Eigen::Matrix4d inv = w.inverse(Eigen::Isometry).matrix();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm[static_cast<std::size_t>(j) * 16 + static_cast<std::size_t>(c * 4 + r)] = static_cast<float>(inv(r, c));
  }
  tinygltf::Skin skin;
  skin.name = scene.name;
  skin.skeleton = scene.nodes.size() == 1 ? scene.nodes[0] : -1;
  for (int j = 0; j < n; ++j) skin.joints.push_back(j);
  skin.inverseBindMatrices = detail::add_accessor(m, ibm.data(), ibm.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4,
                                                  static_cast<std::size_t>(n), 0);
  m.skins.push_back(skin);
  if (o.mesh) {
    // The body in the rest pose: a world-aligned skeleton with the rig's rest world positions
    // (offsets = world differences, tip = towards the first child), so add_body's boxes sit on
    // the rig's bones; vertices weighted to joint j move with node j through the skin.
    Skeleton world;
    for (int j = 0; j < n; ++j) {
      const int pa = rig.parents[static_cast<std::size_t>(j)];
      Eigen::Vector3d tip = Eigen::Vector3d::Zero();
      for (int k = j + 1; k < n; ++k)
        if (rig.parents[static_cast<std::size_t>(k)] == j) {
          tip = wp[static_cast<std::size_t>(k)] - wp[static_cast<std::size_t>(j)];
          break;
        }
      world.add(rig.names[static_cast<std::size_t>(j)], pa,
                pa < 0 ? wp[static_cast<std::size_t>(j)] : Eigen::Vector3d(wp[static_cast<std::size_t>(j)] - wp[static_cast<std::size_t>(pa)]), tip);
    }
    tinygltf::Node body;
    body.name = "body";
    m.nodes.push_back(body);
    const int body_node = static_cast<int>(m.nodes.size()) - 1;
    detail::add_body(m, world, body_node, 0);
    scene.nodes.push_back(body_node);
  }
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

/// Writes `rig` as a binary glTF (.glb): its nodes, skin and (by default) a box body.
inline void write_rig_glb(const std::string& path, const EngineRig& rig, const RigFileOptions& o = {}) {
  detail::save(rig_model(rig, o), path);
}

/// The rig of a glTF model: the joints of skin `skin` (see the header comment). `source` names the
/// file in errors. Throws puppetry::Error on malformed input, naming the node.
inline EngineRig rig_from_model(const tinygltf::Model& m, const std::string& source, int skin = 0) {
  if (m.skins.empty()) throw Error(source + ": no skin (a rig file lists its joints in a skin)");
  if (skin < 0 || skin >= static_cast<int>(m.skins.size()))
    throw Error(source + ": no skin " + std::to_string(skin) + " (the file has " + std::to_string(m.skins.size()) + ")");
  const int nn = static_cast<int>(m.nodes.size());
  const tinygltf::Skin& s = m.skins[static_cast<std::size_t>(skin)];
  if (s.joints.empty()) throw Error(source + ": skin " + std::to_string(skin) + " has no joints");
  // Parents from the children lists: each node at most one parent, no cycle.
  std::vector<int> parent(static_cast<std::size_t>(nn), -1);
  for (int i = 0; i < nn; ++i)
    for (int c : m.nodes[static_cast<std::size_t>(i)].children) {
      if (c < 0 || c >= nn) throw Error(source + ": node " + detail::node_label(m, i) + " has child " + std::to_string(c) + ", not a node");
      if (c == i) throw Error(source + ": node " + detail::node_label(m, i) + " is its own child (a cycle)");
      if (parent[static_cast<std::size_t>(c)] >= 0)
        throw Error(source + ": node " + detail::node_label(m, c) + " is a child of two nodes, " + detail::node_label(m, parent[static_cast<std::size_t>(c)]) +
                    " and " + detail::node_label(m, i));
      parent[static_cast<std::size_t>(c)] = i;
    }
  for (int i = 0; i < nn; ++i) {
    int a = i, steps = 0;
    while (a >= 0 && steps <= nn) {
      a = parent[static_cast<std::size_t>(a)];
      ++steps;
    }
    if (a >= 0) {
      for (int k = 0; k < nn; ++k) a = parent[static_cast<std::size_t>(a)];  // now on the cycle itself
      throw Error(source + ": the node hierarchy has a cycle through node " + detail::node_label(m, a));
    }
  }
  std::vector<char> is_joint(static_cast<std::size_t>(nn), 0);
  for (int j : s.joints) {
    if (j < 0 || j >= nn) throw Error(source + ": skin " + std::to_string(skin) + " lists joint " + std::to_string(j) + ", not a node");
    if (is_joint[static_cast<std::size_t>(j)]) throw Error(source + ": skin " + std::to_string(skin) + " lists node " + detail::node_label(m, j) + " twice");
    is_joint[static_cast<std::size_t>(j)] = 1;
  }
  // World transforms of every node (parents first by memo).
  std::vector<Eigen::Affine3d> world(static_cast<std::size_t>(nn));
  std::vector<char> done(static_cast<std::size_t>(nn), 0);
  std::vector<int> chain;
  for (int i = 0; i < nn; ++i) {
    chain.clear();
    for (int a = i; a >= 0 && !done[static_cast<std::size_t>(a)]; a = parent[static_cast<std::size_t>(a)]) chain.push_back(a);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int a = *it, pa = parent[static_cast<std::size_t>(a)];
      const Eigen::Affine3d local = detail::node_local(m, a, source);
      world[static_cast<std::size_t>(a)] = pa < 0 ? local : world[static_cast<std::size_t>(pa)] * local;
      done[static_cast<std::size_t>(a)] = 1;
    }
  }
  // Joint order: node order when every joint's joint ancestors come before it (what this writer
  // and most exporters do: rig joint j = node j); else depth first from the roots, children in
  // file order. Either way parents first.
  std::vector<int> order;
  bool node_order = true;
  for (int i = 0; i < nn; ++i) {
    if (!is_joint[static_cast<std::size_t>(i)]) continue;
    order.push_back(i);
    for (int a = parent[static_cast<std::size_t>(i)]; a >= 0; a = parent[static_cast<std::size_t>(a)])
      if (is_joint[static_cast<std::size_t>(a)] && a > i) node_order = false;
  }
  if (!node_order) {
    order.clear();
    std::vector<int> stack;
    for (int r = nn - 1; r >= 0; --r)
      if (parent[static_cast<std::size_t>(r)] < 0) stack.push_back(r);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      if (is_joint[static_cast<std::size_t>(i)]) order.push_back(i);
      const auto& ch = m.nodes[static_cast<std::size_t>(i)].children;
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
    }
  }
  std::vector<int> index(static_cast<std::size_t>(nn), -1);
  std::vector<Eigen::Vector3d> wp;
  std::vector<Eigen::Quaterniond> wq;
  EngineRig rig;
  for (int i : order) {
    const Eigen::Affine3d& w = world[static_cast<std::size_t>(i)];
    const Eigen::Matrix3d L = w.linear();
    const Eigen::Vector3d sc(L.col(0).norm(), L.col(1).norm(), L.col(2).norm());
    if (!L.allFinite() || !w.translation().allFinite())
      throw Error(source + ": node " + detail::node_label(m, i) + ": non-finite world transform");
    if (sc.minCoeff() < 1e-9 || sc.maxCoeff() - sc.minCoeff() > 1e-4 * sc.maxCoeff())
      throw Error(source + ": node " + detail::node_label(m, i) + ": zero or non-uniform scale (" + std::to_string(sc.x()) + " " +
                  std::to_string(sc.y()) + " " + std::to_string(sc.z()) + "); a rig's joints need a rotation and a translation");
    const Eigen::Matrix3d R = L / sc.mean();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || R.determinant() < 0)
      throw Error(source + ": node " + detail::node_label(m, i) + ": sheared or mirrored transform (not a rotation)");
    const Eigen::Quaterniond q = Eigen::Quaterniond(R).normalized();
    const Eigen::Vector3d p = w.translation();
    int pa = parent[static_cast<std::size_t>(i)];
    while (pa >= 0 && !is_joint[static_cast<std::size_t>(pa)]) pa = parent[static_cast<std::size_t>(pa)];
    const int rp = pa < 0 ? -1 : index[static_cast<std::size_t>(pa)];
    std::string name = m.nodes[static_cast<std::size_t>(i)].name;
    if (name.empty()) throw Error(source + ": joint node " + std::to_string(i) + " has no name (a rig's joints are found by name)");
    if (rig.find(name) >= 0) throw Error(source + ": joint name '" + name + "' is repeated (node " + std::to_string(i) + ")");
    if (rp < 0) {
      rig.add(name, -1, p, q);
    } else {
      const Eigen::Quaterniond qp = wq[static_cast<std::size_t>(rp)];
      rig.add(name, rp, qp.conjugate() * (p - wp[static_cast<std::size_t>(rp)]), qp.conjugate() * q);
    }
    index[static_cast<std::size_t>(i)] = rig.size() - 1;
    wp.push_back(p);
    wq.push_back(q);
  }
  rig.validate();
  return rig;
}

/// Reads a rig from a glTF file (.glb binary, or .gltf JSON by extension): the first skin's joints.
inline EngineRig read_rig_glb(const std::string& path) {
  tinygltf::TinyGLTF io;
  tinygltf::Model m;
  std::string err, warn;
  const bool gltf_json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".gltf") == 0;
  const bool ok = gltf_json ? io.LoadASCIIFromFile(&m, &err, &warn, path) : io.LoadBinaryFromFile(&m, &err, &warn, path);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw Error(path + ": not a readable glTF " + std::string(gltf_json ? "file" : "binary (.glb)") + (err.empty() ? "" : ": " + err));
  }
  return rig_from_model(m, path);
}

}  // namespace puppetry::gltf
