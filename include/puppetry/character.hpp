// puppetry — Character: the facade an engine drives (docs/embedding.md): one character over a
// built PuppetModel (build_puppet, or load_puppet_model from a saved file), its Controller
// (control/controller.hpp, paper Fig. 2's runtime) behind a pointer. Per tracker frame
// update(frame), per render frame advance(dt), the pose written into the engine's spans; no call
// allocates. With puppetry::compiled linked this header only declares: the definitions are
// compiled once in the compiled unit, so a TU that drives a character compiles in about a second
// (scripts/compile-times.sh); header-only, they follow inline (detail/character_impl.hpp).
#pragma once

#include <puppetry/control/character_output.hpp>
#include <puppetry/control/character_state.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/detail/header_only.hpp>

#include <Eigen/Core>

#include <memory>
#include <string>

namespace puppetry {

struct PuppetModel;        // build/puppet_model.hpp
struct ControllerOptions;  // control/controller.hpp
class PuppetRecogniser;
class PaperPuppetRecogniser;
template <class R>
class Controller;

class Character {
 public:
  /// One character over `model` (either method), with the model's controller options.
  explicit Character(std::shared_ptr<const PuppetModel> model);
  /// ... with other options (start from model->controller_options(); control/controller.hpp).
  Character(std::shared_ptr<const PuppetModel> model, const ControllerOptions& options);
  Character(Character&&) noexcept;
  Character& operator=(Character&&) noexcept;
  ~Character();

  /// A tracker frame arrived (dt from the frames' timestamps): recognise and advance.
  const CharacterState& update(const TrackerFrame& frame);
  /// The one-call form: recognise `frame` and advance by dt seconds.
  const CharacterState& update(const TrackerFrame& frame, double dt);
  /// A render frame between tracker frames: the character moves on by dt, the performer
  /// extrapolated (at most ControllerOptions::max_extrapolation), the recogniser not pushed.
  const CharacterState& advance(double dt);
  /// After a tracking gap or a change of performer: the recogniser forgets its window.
  void reset_tracking();
  /// Calibrates from frames of a neutral stance (else the first frames calibrate).
  void calibrate(const TrackerFrame* frames, int n);
  /// The engine moved the character's root (after applying root_delta, collisions, teleports).
  void set_root(const Eigen::Vector3d& position, double yaw);

  /// Local and/or world transforms (either pointer may be null) into `count` >= skeleton().size()
  /// elements; the default space is Root when the engine owns the root, else World.
  void write_transforms(JointTransform<float>* local, JointTransform<float>* world, int count) const;
  void write_transforms(JointTransform<double>* local, JointTransform<double>* world, int count) const;
  void write_transforms(JointTransform<float>* local, JointTransform<float>* world, int count, OutputSpace space) const;
  void write_transforms(JointTransform<double>* local, JointTransform<double>* world, int count, OutputSpace space) const;

  const CharacterState& state() const;
  const Skeleton& skeleton() const;
  const PuppetModel& model() const;
  /// The name of motion `motion` of the model ("-" for -1, i.e. none / DM).
  const std::string& motion_name(int motion) const;

  /// The Controller underneath, for what the facade does not forward (environment, objects,
  /// the filter; include control/controller.hpp): the default method's, or null.
  Controller<PuppetRecogniser>* controller();
  /// The paper method's Controller, or null.
  Controller<PaperPuppetRecogniser>* paper_controller();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads a model written by save_puppet_model (io/puppet_model_io.hpp): an engine loads the
/// trained model at start-up instead of training. Throws puppetry::Error naming the file.
std::shared_ptr<const PuppetModel> load_puppet_model(const std::string& path);

}  // namespace puppetry

#if PUPPETRY_DEFINE(CHARACTER)
#include <puppetry/detail/character_impl.hpp>
#endif
