# flight_scorer: flight.json of a closed-loop flight from its gt_flight ground truth (issue 21).
trailscope_add_plugin(flight_scorer SOURCES node.cpp)
