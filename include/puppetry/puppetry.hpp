// puppetry — umbrella header: every header that needs only Eigen. Headers that need
// nlohmann-json (<puppetry/io/labels_json.hpp>, target puppetry::json) or FLANN
// (<puppetry/recognition/flann_search.hpp>, <puppetry/recognition/flann_recogniser_search.hpp>, target puppetry::flann)
// are included on their own.
#pragma once

// core model
#include <puppetry/core/angles.hpp>
#include <puppetry/core/azure_kinect.hpp>
#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/clip.hpp>
#include <puppetry/core/humanoid.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/mediapipe_pose.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/rotation.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

// input: skeleton sources, normalisation, performer space
#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/input/performer_space.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_filter.hpp>
#include <puppetry/input/tracker_model.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

// recognition: the default data-driven recogniser
#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/intention_filter.hpp>
#include <puppetry/recognition/knn_search.hpp>
#include <puppetry/recognition/library_clip_map.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/performer_examples.hpp>
#include <puppetry/recognition/puppet_recogniser.hpp>
#include <puppetry/recognition/recogniser.hpp>

// recognition/paper: the paper's method (Eq. 1-5, Algorithm 1)
#include <puppetry/recognition/paper/combination_table.hpp>
#include <puppetry/recognition/paper/constraint_gate.hpp>
#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/features.hpp>
#include <puppetry/recognition/paper/joint_labels.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>
#include <puppetry/recognition/paper/paper_model.hpp>
#include <puppetry/recognition/paper/paper_puppet_recogniser.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>
#include <puppetry/recognition/paper/thresholds.hpp>

// control: retargeting, clip player, composer, action controller
#include <puppetry/control/action_controller.hpp>
#include <puppetry/control/character_events.hpp>
#include <puppetry/control/character_output.hpp>
#include <puppetry/control/character_state.hpp>
#include <puppetry/control/clip_player.hpp>
#include <puppetry/control/composer.hpp>
#include <puppetry/control/controller.hpp>
#include <puppetry/control/environment.hpp>
#include <puppetry/control/joint_array.hpp>
#include <puppetry/control/object_behaviour.hpp>
#include <puppetry/control/retarget.hpp>
#include <puppetry/control/rig_binding.hpp>
#include <puppetry/control/two_bone_ik.hpp>

// version and the extension points (traits + static_asserts on the shipped types)
#include <puppetry/concepts.hpp>
#include <puppetry/version.hpp>

// build: the offline builder (clips + performer takes + config -> the model a character runs on)
#include <puppetry/build/build_puppet.hpp>
#include <puppetry/build/performer_take.hpp>
#include <puppetry/build/puppet_config.hpp>
#include <puppetry/build/puppet_model.hpp>
#include <puppetry/build/puppet_motions.hpp>
#include <puppetry/build/puppet_sources.hpp>

// the facade: one character over a built model (Controller behind a pointer), and the saved model
#include <puppetry/character.hpp>
#include <puppetry/io/puppet_model_io.hpp>
