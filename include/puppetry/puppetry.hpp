// puppetry — umbrella header: every header that needs only Eigen. Headers that need
// nlohmann-json (<puppetry/io/labels_json.hpp>, target puppetry::json) or FLANN
// (<puppetry/flann_search.hpp>, <puppetry/flann_recogniser_search.hpp>, target puppetry::flann)
// are included on their own.
#pragma once

#include <puppetry/action_controller.hpp>
#include <puppetry/body_parts.hpp>
#include <puppetry/clip.hpp>
#include <puppetry/clip_player.hpp>
#include <puppetry/combination_table.hpp>
#include <puppetry/composer.hpp>
#include <puppetry/constraint_gate.hpp>
#include <puppetry/controller.hpp>
#include <puppetry/environment.hpp>
#include <puppetry/exhaustive_search.hpp>
#include <puppetry/feature_window.hpp>
#include <puppetry/features.hpp>
#include <puppetry/heading_features.hpp>
#include <puppetry/intention.hpp>
#include <puppetry/intention_filter.hpp>
#include <puppetry/joint_labels.hpp>
#include <puppetry/joint_map.hpp>
#include <puppetry/knn_search.hpp>
#include <puppetry/mask_search.hpp>
#include <puppetry/motion_database.hpp>
#include <puppetry/object_behaviour.hpp>
#include <puppetry/paper_model.hpp>
#include <puppetry/paper_recogniser.hpp>
#include <puppetry/performer_examples.hpp>
#include <puppetry/performer_simulator.hpp>
#include <puppetry/performer_space.hpp>
#include <puppetry/pose.hpp>
#include <puppetry/recogniser.hpp>
#include <puppetry/retarget.hpp>
#include <puppetry/skeleton.hpp>
#include <puppetry/skeleton_source.hpp>
#include <puppetry/thresholds.hpp>
#include <puppetry/tracker_filter.hpp>
#include <puppetry/tracker_frame.hpp>
#include <puppetry/tracker_normaliser.hpp>
#include <puppetry/two_bone_ik.hpp>
