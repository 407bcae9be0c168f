// The protocols of the hybrid scenarios (thesis Ch. 7, issue 13; the table entries are in
// scenarios.cpp): a hybrid teach (hybrid_teach.yaml) of a route of path and landmark legs in
// params/worlds/hybrid_loop.yaml, then one or more mission phases (hybrid_replay.yaml).
#pragma once

#include <filesystem>

#include "options.hpp"
#include "report.hpp"

namespace exabot::experiment::app {

// thesis 7.4: the 68 m loop taught once, replayed --loops times from 0.6 m right; the same loop
// taught as a pure landmark route for the map size.
void run_hybrid_loop(const Options& o, const std::filesystem::path& dir, Report& report);
// A map of 7 places with a diagonal shortcut across the plaza; going to a place, the shortcut
// is blocked (camera dark while the mission is on it): failed, marked, route planned again.
void run_route_replan(const Options& o, const std::filesystem::path& dir, Report& report);
// Path A entered 0.5 m aside and 30 deg off, seeded with the taught edge's appearance.
void run_path_entrance(const Options& o, const std::filesystem::path& dir, Report& report);
// The camera goes dark in the middle of an edge: the robot must slow, then stop.
void run_lost(const Options& o, const std::filesystem::path& dir, Report& report);
// `make demo`: teach, replay and go to a named place on the loop world's path A and plaza.
void run_hybrid_demo(const Options& o, const std::filesystem::path& dir, Report& report);

}  // namespace exabot::experiment::app
