// puppetry — the real Kinect dataset readers in one include (UTKinect-Action3D, MSR Action3D,
// MIMICRY.tsv labels); see each header.
#pragma once

#include <adapters/datasets/common.hpp>
#include <adapters/datasets/mimicry.hpp>
#include <adapters/datasets/msr_action3d.hpp>
#include <adapters/datasets/utkinect.hpp>
