// puppetry adapters — performer.tsv: the labels of a scripted or annotated performance, one
// stretch a row (tab-separated, header row; columns t0, t1, mode, motion, user_parts[, note]):
// the ground truth of data/demo/performer.jsonl and the labels of a mimicry take
// (data/demo/mimicry.tsv). Errors name the file and line.
#pragma once

#include <puppetry/build/performer_take.hpp>
#include <puppetry/core/skeleton.hpp>  // puppetry::Error

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry::recording {

inline std::vector<TimedLabel> read_performer_labels(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open");
  std::vector<TimedLabel> v;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1 || line.empty()) continue;
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) c.push_back(cell);
    if (c.size() < 5) throw Error(path + ":" + std::to_string(n) + ": expected t0, t1, mode, motion, user_parts");
    TimedLabel s;
    try {
      s.t0 = std::stod(c[0]);
      s.t1 = std::stod(c[1]);
    } catch (const std::exception&) {
      throw Error(path + ":" + std::to_string(n) + ": t0 / t1 are not numbers");
    }
    s.mode = c[2];
    s.motion = c[3];
    s.user_parts = c[4];
    if (c.size() > 5) s.note = c[5];
    if (s.mode != "DM" && s.mode != "MC" && s.mode != "HC") throw Error(path + ":" + std::to_string(n) + ": mode '" + s.mode + "'");
    v.push_back(s);
  }
  return v;
}

}  // namespace puppetry::recording
