// puppetry — umbrella header: the core (Eigen only). Headers needing nlohmann-json
// (<puppetry/io/...>) or FLANN (<puppetry/flann_search.hpp>) are included on their own.
#pragma once

#include <puppetry/body_parts.hpp>
#include <puppetry/clip.hpp>
#include <puppetry/intention.hpp>
#include <puppetry/joint_map.hpp>
#include <puppetry/pose.hpp>
#include <puppetry/skeleton.hpp>
#include <puppetry/tracker_frame.hpp>
