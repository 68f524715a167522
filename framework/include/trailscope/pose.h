// The poses of the packets: trailscope::Sim3, a similarity T_a_b with x_a = s·R·x_b + t, defined in
// the house vocabulary (trailscope/types/sim3.h) so that the cores and eval share it.
#pragma once

#include <trailscope/types/sim3.h>
