// puppetry — the definitions behind the Character facade (character.hpp): compiled once in
// puppetry::compiled, or inline in a header-only build (detail/header_only.hpp). The model's
// method picks the Controller: Controller<PuppetRecogniser> (default) or
// Controller<PaperPuppetRecogniser> (the paper's, Sect. 4); each call forwards to it.
#pragma once

#include <puppetry/build/puppet_model.hpp>
#include <puppetry/character.hpp>
#include <puppetry/control/controller.hpp>
#include <puppetry/io/puppet_model_io.hpp>
#include <puppetry/recognition/paper/paper_puppet_recogniser.hpp>
#include <puppetry/recognition/puppet_recogniser.hpp>

#include <memory>
#include <string>
#include <utility>

namespace puppetry {

struct Character::Impl {
  std::shared_ptr<const PuppetModel> model;
  std::unique_ptr<Controller<PuppetRecogniser>> standard;     // PuppetMethod::Default
  std::unique_ptr<Controller<PaperPuppetRecogniser>> paper;   // PuppetMethod::Paper

  Impl(std::shared_ptr<const PuppetModel> m, const ControllerOptions& opt) : model(std::move(m)) {
    if (!model) throw Error("Character: no puppet model");
    if (model->method == PuppetMethod::Paper)
      paper = std::make_unique<Controller<PaperPuppetRecogniser>>(model->character, model->library, model->paper_recogniser(), opt);
    else
      standard = std::make_unique<Controller<PuppetRecogniser>>(model->character, model->library, model->recogniser(), opt);
  }

  /// f(controller) on the one Controller this character has.
  template <class F>
  decltype(auto) visit(F&& f) {
    return standard ? f(*standard) : f(*paper);
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    return standard ? f(static_cast<const Controller<PuppetRecogniser>&>(*standard))
                    : f(static_cast<const Controller<PaperPuppetRecogniser>&>(*paper));
  }
};

PUPPETRY_FUNC Character::Character(std::shared_ptr<const PuppetModel> model) {
  if (!model) throw Error("Character: no puppet model");
  const ControllerOptions opt = model->controller_options();
  impl_ = std::make_unique<Impl>(std::move(model), opt);
}
PUPPETRY_FUNC Character::Character(std::shared_ptr<const PuppetModel> model, const ControllerOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), options)) {}
PUPPETRY_FUNC Character::Character(Character&&) noexcept = default;
PUPPETRY_FUNC Character& Character::operator=(Character&&) noexcept = default;
PUPPETRY_FUNC Character::~Character() = default;

PUPPETRY_FUNC const CharacterState& Character::update(const TrackerFrame& frame) {
  return impl_->visit([&](auto& c) -> const CharacterState& { return c.update(frame); });
}
PUPPETRY_FUNC const CharacterState& Character::update(const TrackerFrame& frame, double dt) {
  return impl_->visit([&](auto& c) -> const CharacterState& { return c.update(frame, dt); });
}
PUPPETRY_FUNC const CharacterState& Character::advance(double dt) {
  return impl_->visit([&](auto& c) -> const CharacterState& { return c.advance(dt); });
}
PUPPETRY_FUNC void Character::reset_tracking() {
  impl_->visit([](auto& c) { c.recogniser().reset(); });
}
PUPPETRY_FUNC void Character::calibrate(const TrackerFrame* frames, int n) {
  impl_->visit([&](auto& c) { c.calibrate(frames, n); });
}
PUPPETRY_FUNC void Character::set_root(const Eigen::Vector3d& position, double yaw) {
  impl_->visit([&](auto& c) { c.set_root(position, yaw); });
}
PUPPETRY_FUNC void Character::write_transforms(JointTransform<float>* local, JointTransform<float>* world, int count) const {
  impl_->visit([&](const auto& c) { c.write_transforms(local, world, count); });
}
PUPPETRY_FUNC void Character::write_transforms(JointTransform<double>* local, JointTransform<double>* world, int count) const {
  impl_->visit([&](const auto& c) { c.write_transforms(local, world, count); });
}
PUPPETRY_FUNC void Character::write_transforms(JointTransform<float>* local, JointTransform<float>* world, int count,
                                               OutputSpace space) const {
  impl_->visit([&](const auto& c) { c.write_transforms(local, world, count, space); });
}
PUPPETRY_FUNC void Character::write_transforms(JointTransform<double>* local, JointTransform<double>* world, int count,
                                               OutputSpace space) const {
  impl_->visit([&](const auto& c) { c.write_transforms(local, world, count, space); });
}

PUPPETRY_FUNC const CharacterState& Character::state() const {
  return impl_->visit([](const auto& c) -> const CharacterState& { return c.state(); });
}
PUPPETRY_FUNC const Skeleton& Character::skeleton() const {
  return impl_->visit([](const auto& c) -> const Skeleton& { return c.skeleton(); });
}
PUPPETRY_FUNC const PuppetModel& Character::model() const { return *impl_->model; }
PUPPETRY_FUNC const std::string& Character::motion_name(int motion) const {
  static const std::string none = "-";
  const auto& names = impl_->model->motions;
  return motion >= 0 && motion < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(motion)] : none;
}
PUPPETRY_FUNC Controller<PuppetRecogniser>* Character::controller() { return impl_->standard.get(); }
PUPPETRY_FUNC Controller<PaperPuppetRecogniser>* Character::paper_controller() { return impl_->paper.get(); }

}  // namespace puppetry
