// puppetry — joint labels (paper Sect. 4.2, Fig. 7) read from / written to JSON (nlohmann-json;
// link puppetry::json). Format: data/labels/paper.json.
#pragma once

#include <puppetry/recognition/paper/joint_labels.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry {

// Format:
//   {
//     "joints":  ["head", "neck", ...],        optional; default the 15 TrackerJoint names
//     "motions": [
//       {"name": "idle", "active": ["head", ...], "constrained": ["left_foot", "right_foot"]},
//       ...                                     "constrained" optional (default none)
//     ]
//   }
// Keys "comment", "description", "source", "notes" and any key starting with "_" are allowed
// and ignored (top level and per motion); any other key is an error (it catches typos such as
// "activ"). Every error names the file and what is wrong (motion index and name, joint).

namespace labels_json_detail {
inline bool ignorable(const std::string& k) {
  return k == "comment" || k == "description" || k == "source" || k == "notes" || (!k.empty() && k[0] == '_');
}
inline std::vector<std::string> names(const nlohmann::json& v, const std::string& where) {
  if (!v.is_array()) throw Error(where + " must be an array of joint names, not " + std::string(v.type_name()));
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) throw Error(where + "[" + std::to_string(i) + "] must be a joint name (string), not " + std::string(v[i].type_name()));
    const std::string n = v[i].get<std::string>();
    if (!seen.insert(n).second) throw Error(where + ": joint '" + n + "' listed twice");
    out.push_back(n);
  }
  return out;
}
}  // namespace labels_json_detail

/// Labels from a parsed JSON document; `source` (a file name) prefixes every error message.
inline MotionLabels labels_from_json(const nlohmann::json& j, const std::string& source) {
  using namespace labels_json_detail;
  if (!j.is_object()) throw Error(source + ": top level must be an object with \"motions\"");
  MotionLabels l = MotionLabels::tracker_joints();
  l.source = source;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "joints" && it.key() != "motions" && !ignorable(it.key()))
      throw Error(source + ": unknown key \"" + it.key() + "\" (expected \"joints\", \"motions\")");
  if (j.contains("joints")) {
    l.joints = names(j.at("joints"), source + ": \"joints\"");
    if (l.joints.empty()) throw Error(source + ": \"joints\" is empty");
  }
  if (!j.contains("motions")) throw Error(source + ": missing \"motions\"");
  const nlohmann::json& ms = j.at("motions");
  if (!ms.is_array()) throw Error(source + ": \"motions\" must be an array, not " + std::string(ms.type_name()));
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const nlohmann::json& m = ms[i];
    std::string where = source + ": motion " + std::to_string(i);
    if (!m.is_object()) throw Error(where + " must be an object");
    if (!m.contains("name") || !m.at("name").is_string()) throw Error(where + " has no \"name\" string");
    const std::string name = m.at("name").get<std::string>();
    where += " '" + name + "'";
    for (auto it = m.begin(); it != m.end(); ++it)
      if (it.key() != "name" && it.key() != "active" && it.key() != "constrained" && !ignorable(it.key()))
        throw Error(where + ": unknown key \"" + it.key() + "\" (expected \"name\", \"active\", \"constrained\")");
    if (!m.contains("active")) throw Error(where + " has no \"active\" joints");
    const auto active = names(m.at("active"), where + ": \"active\"");
    const auto constrained = m.contains("constrained") ? names(m.at("constrained"), where + ": \"constrained\"") : std::vector<std::string>{};
    MotionLabel lab;
    lab.name = name;
    lab.active = l.mask_of(active, "motion " + std::to_string(i) + " '" + name + "' \"active\"");
    lab.constrained = l.mask_of(constrained, "motion " + std::to_string(i) + " '" + name + "' \"constrained\"");
    l.motions.push_back(lab);
  }
  l.validate();
  return l;
}

/// Labels from a JSON file. Throws puppetry::Error naming the file: unreadable, not JSON (with
/// the parser's position), or invalid labels.
inline MotionLabels read_labels_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open labels file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not valid JSON: " + e.what());
  }
  return labels_from_json(j, path);
}

/// Labels as JSON (joint lists by name; the joints array always written).
inline nlohmann::json labels_to_json(const MotionLabels& l) {
  nlohmann::json j;
  j["joints"] = l.joints;
  j["motions"] = nlohmann::json::array();
  for (const MotionLabel& m : l.motions)
    j["motions"].push_back({{"name", m.name}, {"active", l.names_of(m.active)}, {"constrained", l.names_of(m.constrained)}});
  return j;
}

/// Writes labels to a JSON file (2-space indent). Throws puppetry::Error naming the file.
inline void write_labels_json(const MotionLabels& l, const std::string& path) {
  l.validate();
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot write labels file");
  out << labels_to_json(l).dump(2) << "\n";
  if (!out) throw Error(path + ": write failed");
}

}  // namespace puppetry
