// puppetry — PaperPuppetRecogniser: the paper's method (PaperRecogniser, MaskSearch, Sect. 4.3-4.4)
// as the Controller's recogniser over a built model: a FeatureWindow of the model's window, the
// labels' motions mapped onto the library's by name (build_puppet), Intention::combination the
// CombinationTable index of the result, Intention::clip -1 (the paper's search names no clip).
// Per frame: allocation-free.
#pragma once

#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>

#include <memory>
#include <utility>
#include <vector>

namespace puppetry {

class PaperPuppetRecogniser {
 public:
  /// `to_library[i]`: library motion of the labels' motion i (-1: none, decided as DM).
  PaperPuppetRecogniser(std::shared_ptr<PaperRecogniser<float>> rec, int window_frames, std::vector<int> to_library)
      : rec_(std::move(rec)), window_(window_frames), to_library_(std::move(to_library)) {
    if (!rec_) throw Error("PaperPuppetRecogniser: no recogniser");
  }

  const Intention& push(const TrackerFrame& f) {
    window_.push(f);
    if (!window_.full()) {
      out_ = Intention{};
      return out_;
    }
    rec_->recognise(window_, out_);
    if (out_.mode != Mode::DM) {
      const int m = out_.motion >= 0 && out_.motion < static_cast<int>(to_library_.size()) ? to_library_[out_.motion] : -1;
      if (m < 0) out_ = Intention{};
      else out_.motion = m;
    }
    out_.clip = out_.db_clip = -1;
    out_.clip_time = out_.db_clip_time = 0.0;
    return out_;
  }

  void reset() { window_.clear(); }
  int window_frames() const { return window_.capacity(); }
  const PaperRecogniser<float>& recogniser() const { return *rec_; }

 private:
  std::shared_ptr<PaperRecogniser<float>> rec_;  // owned by this recogniser (PuppetModel::paper_recogniser makes one each)
  FeatureWindow window_;
  std::vector<int> to_library_;
  Intention out_;
};

}  // namespace puppetry
