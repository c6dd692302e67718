// puppetry — performer-space examples from files: the rows of a MIMICRY.tsv index (UTKinect,
// MSR Action3D; DESIGN.md "Real trackers") as prepared 30 Hz TrackerJoint recordings with a class
// per frame, each subject's standing calibration, adding them to a MotionDatabase, and the teach
// step's recording (the puppetry recording format, adapters/recording/). Offline; needs
// puppetry::json for the recording part only.
#pragma once

#include <adapters/datasets/mimicry.hpp>

#include <puppetry/input/performer_space.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/performer_examples.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace puppetry {
namespace performer {

/// One recording file of a MIMICRY index, prepared (15 TrackerJoints at `rate`, sensor
/// coordinates, not levelled) with the row covering each frame.
struct MimicryRecording {
  std::string file, format, subject;  ///< subject as in the index ("s01")
  std::string person;                 ///< format + ":" + subject (one person per dataset and subject)
  PreparedFrames frames;
  std::vector<int> row;               ///< per frame: index into rows() of the row covering it, -1 none
  std::vector<std::uint8_t> still;    ///< per frame: still_frames()
  std::vector<std::uint8_t> standing; ///< per frame: still and covered by no row (UTKinect only: MSR files are one action each)
};

/// A loaded MIMICRY index.
struct MimicrySet {
  std::vector<datasets::MimicryRow> rows;
  std::vector<MimicryRecording> recordings;
  double rate = 30.0;

  /// Subjects in index order ("s01", ...).
  std::vector<std::string> subjects() const {
    std::vector<std::string> s;
    for (const auto& r : recordings)
      if (std::find(s.begin(), s.end(), r.subject) == s.end()) s.push_back(r.subject);
    return s;
  }
  /// The row class of frame k of recording r ("" when no row covers it).
  const std::string& cls(const MimicryRecording& r, std::size_t k) const {
    static const std::string none;
    const int i = r.row[k];
    return i < 0 ? none : rows[static_cast<std::size_t>(i)].cls;
  }
};

/// Options of load_mimicry.
struct MimicryOptions {
  double rate = 30.0;           ///< the recogniser's rate
  double max_gap = 0.5;         ///< resampler gap (s)
  int still_window = 15;        ///< still_frames window (frames at `rate`)
  double still_deviation = 0.10;///< still_frames max deviation (m)
  double still_travel = 0.15;   ///< still_frames max root travel (m/s); <= 0: no travel test (the definition before issue 8's walk fix)
  double upright = 0.9;         ///< still frames must be this upright (see load_mimicry)
};

/// Head height above the mean of the feet (m), the "upright" measure of still frames.
inline double body_height(const TrackerFrame& f) {
  return f.position[kHead].y() - 0.5 * (f.position[kLeftFoot].y() + f.position[kRightFoot].y());
}

/// Reads MIMICRY.tsv and every file it names (each once): maps them onto the 15 TrackerJoints
/// (kinect_v1_map / msr_action3d_map), resamples to `rate` with gap resets, and labels every
/// frame with the row whose range holds it (UTKinect ids = t * 30; MSR 1-based frames = t * 15 + 1).
/// still: still_frames() and upright (head-over-feet height >= upright x the 90th percentile of
/// that height over the file's still frames); standing (UTKinect): still and in no labelled range.
inline MimicrySet load_mimicry(const std::string& tsv, const MimicryOptions& opt = {}) {
  MimicrySet set;
  set.rate = opt.rate;
  datasets::MimicryIndex index(tsv);
  set.rows = index.rows();
  std::vector<std::string> files;
  for (const auto& r : set.rows)
    if (std::find(files.begin(), files.end(), r.file) == files.end()) files.push_back(r.file);
  const JointMap ut = kinect_v1_map(), msr = msr_action3d_map();
  for (const auto& file : files) {
    const datasets::MimicryRow* first = nullptr;
    for (const auto& r : set.rows)
      if (r.file == file) { first = &r; break; }
    const datasets::DatasetFrames& d = index.file(*first);
    const bool is_ut = first->format == "utkinect";
    MimicryRecording rec;
    rec.file = file;
    rec.format = first->format;
    rec.subject = first->subject;
    rec.person = first->format + ":" + first->subject;
    rec.frames = prepare_frames(d.frames, is_ut ? &ut : &msr, opt.rate, opt.max_gap);
    rec.row.assign(rec.frames.size(), -1);
    for (std::size_t k = 0; k < rec.frames.size(); ++k) {
      const double t = rec.frames.frames[k].time;
      const double id = is_ut ? t * 30.0 : t * 15.0 + 1.0;
      for (std::size_t i = 0; i < set.rows.size(); ++i) {
        const auto& r = set.rows[i];
        if (r.file != file) continue;
        if (id >= r.first - 1e-6 && id <= r.last + 1e-6) { rec.row[k] = static_cast<int>(i); break; }
      }
    }
    rec.still = still_frames(rec.frames, opt.still_window, opt.still_deviation, opt.still_travel);
    rec.standing.assign(rec.frames.size(), 0);
    if (is_ut)
      for (std::size_t k = 0; k < rec.frames.size(); ++k) rec.standing[k] = rec.still[k] && rec.row[k] < 0;
    set.recordings.push_back(std::move(rec));
  }
  // upright: head above the feet by at least `upright` x the 90th percentile of that height over
  // the person's still frames in all their recordings (sitting, crouching, bending are still too)
  std::map<std::string, std::vector<double>> heights;
  for (const auto& r : set.recordings)
    for (std::size_t k = 0; k < r.frames.size(); ++k)
      if (r.still[k]) heights[r.person].push_back(body_height(r.frames.frames[k]));
  for (auto& r : set.recordings) {
    auto& h = heights[r.person];
    std::sort(h.begin(), h.end());
    const double ref = h.empty() ? 0.0 : h[static_cast<std::size_t>(0.9 * (h.size() - 1))];
    for (std::size_t k = 0; k < r.frames.size(); ++k) {
      if (r.still[k] && !(body_height(r.frames.frames[k]) >= opt.upright * ref)) r.still[k] = 0;
      r.standing[k] = r.standing[k] && r.still[k];
    }
  }
  return set;
}

/// The frames a person's standing calibration is taken from: UTKinect standing frames (still and
/// unlabelled), else (MSR Action3D: no standing recording) still frames of any of the person's
/// recordings, else the first `fallback` frames of each. At most `max_frames` (the first ones).
inline std::vector<TrackerFrame> calibration_frames(const MimicrySet& set, const std::string& person, int max_frames = 600,
                                                    int fallback = 8) {
  std::vector<TrackerFrame> out;
  for (int pass = 0; pass < 3 && out.empty(); ++pass)
    for (const auto& r : set.recordings) {
      if (r.person != person) continue;
      for (std::size_t k = 0; k < r.frames.size() && static_cast<int>(out.size()) < max_frames; ++k) {
        const bool take = pass == 0 ? r.standing[k] != 0 : pass == 1 ? r.still[k] != 0 : k < static_cast<std::size_t>(fallback);
        if (take) out.push_back(r.frames.frames[k]);
      }
    }
  return out;
}

/// Calibrates every person of the set (calibrate() on calibration_frames()); persons whose
/// calibration fails get none (the error message is stored).
struct PersonCalibration {
  PerformerCalibration calibration;
  int frames = 0;
  std::string error;
};
inline std::map<std::string, PersonCalibration> calibrate_persons(const MimicrySet& set, const BodyProportions* database_idle,
                                                                 const CalibrationOptions& opt = {}) {
  std::map<std::string, PersonCalibration> out;
  for (const auto& r : set.recordings) {
    if (out.count(r.person)) continue;
    PersonCalibration pc;
    const auto f = calibration_frames(set, r.person);
    pc.frames = static_cast<int>(f.size());
    try {
      pc.calibration = calibrate(f.data(), static_cast<int>(f.size()), database_idle, opt);
    } catch (const Error& e) {
      pc.error = e.what();
    }
    out[r.person] = pc;
  }
  return out;
}

/// What add_mimicry_examples adds.
struct ExampleOptions {
  bool database_motions = true;  ///< rows whose class is a database motion (walk_forward, run_forward, ...)
  bool standing_as_idle = true;  ///< UTKinect standing frames as examples of `idle`
  bool others = false;           ///< other:... rows, as outside-the-database clips (never trained on)
  std::string idle = "idle";
};

/// Adds the examples of the recordings whose subject passes `use_subject` to `db`, each run
/// through its person's calibration and a fresh stabiliser. Returns the indices of the clips
/// added (mark them as performer clips for calibrate_performer_thresholds).
template <class Features, class UseSubject>
std::vector<int> add_mimicry_examples(MotionDatabase<Features>& db, const MimicrySet& set,
                                      const std::map<std::string, PersonCalibration>& cal, UseSubject&& use_subject,
                                      const ExampleOptions& opt = {}, const StabiliserOptions& stab = {}, bool stabilise = true) {
  std::vector<int> added;
  for (const auto& r : set.recordings) {
    if (!use_subject(r.subject)) continue;
    auto it = cal.find(r.person);
    PerformerInput input(it != cal.end() ? it->second.calibration : PerformerCalibration{}, stab);
    input.set_stabilise(stabilise);
    PreparedFrames p = r.frames;
    apply_input(p, input);
    // per row
    std::vector<int> rows_here;
    for (int i : r.row)
      if (i >= 0 && std::find(rows_here.begin(), rows_here.end(), i) == rows_here.end()) rows_here.push_back(i);
    for (int i : rows_here) {
      const auto& row = set.rows[static_cast<std::size_t>(i)];
      const bool in_db = row.in_database();
      const int m = in_db ? db.motion_index(row.cls) : kLabelNone;
      if (in_db && (!opt.database_motions || m < 0)) continue;
      if (!in_db && !opt.others) continue;
      std::vector<std::uint8_t> sel(p.size());
      for (std::size_t k = 0; k < p.size(); ++k) sel[k] = r.row[k] == i;
      auto a = add_performer_frames(db, r.person + ":" + row.cls + ":" + std::to_string(row.line), r.person, m, p, &sel, !in_db);
      added.insert(added.end(), a.begin(), a.end());
    }
    if (opt.standing_as_idle) {
      const int m = db.motion_index(opt.idle);
      if (m >= 0) {
        auto a = add_performer_frames(db, r.person + ":standing", r.person, m, p, &r.standing);
        added.insert(added.end(), a.begin(), a.end());
      }
    }
  }
  return added;
}

/// One call for a program's `--mimicry INDEX.tsv` (offline): loads the index, calibrates every
/// person on their standing frames (pose map off by default: measured better with examples),
/// adds their examples to `db` (persons whose subject equals `exclude_subject` left out) and
/// returns which clips of `db` are performer clips, for calibrate_performer_thresholds() after
/// db.build_windows() and train_recogniser().
struct MimicryTraining {
  std::vector<std::uint8_t> performer_clip;  ///< per clip of db
  std::map<std::string, PersonCalibration> calibrations;
  int clips_added = 0;
};
template <class Features>
MimicryTraining add_mimicry_index(MotionDatabase<Features>& db, const std::string& tsv, const std::string& exclude_subject = "",
                                  const ExampleOptions& examples = {}, CalibrationOptions calibration = [] {
                                    CalibrationOptions c;
                                    c.proportions = false;
                                    return c;
                                  }(),
                                  const StabiliserOptions& stabiliser = {}) {
  MimicrySet set = load_mimicry(tsv, MimicryOptions{db.rate});
  MimicryTraining t;
  BodyProportions idle;
  if (calibration.proportions) idle = database_idle_proportions(db);
  t.calibrations = calibrate_persons(set, calibration.proportions ? &idle : nullptr, calibration);
  const auto added = add_mimicry_examples(db, set, t.calibrations, [&](const std::string& s) { return s != exclude_subject; },
                                          examples, stabiliser, true);
  t.performer_clip.assign(db.clips.size(), 0);
  for (int c : added) t.performer_clip[static_cast<std::size_t>(c)] = 1;
  t.clips_added = static_cast<int>(added.size());
  return t;
}

}  // namespace performer
}  // namespace puppetry
