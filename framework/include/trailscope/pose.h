// The poses of the packets (docs/conventions.md, "Axes, poses, the ground"): trailscope::Sim3, a
// similarity T_a_b with x_a = s·R·x_b + t, from the vocabulary (trailscope/types/sim3.h).
#pragma once

#include <trailscope/types/sim3.h>
