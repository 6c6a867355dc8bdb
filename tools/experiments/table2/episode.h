/* The episode generator of the Table II experiment: one seeded draw of a
 * short foggy scene (the ego, ten volunteers, pedestrians, fog, channel
 * load) as a cp-world scenario built in memory. The distributions are fixed
 * here and documented in tools/experiments/table2/README.md ("Episodes");
 * they were fixed before any result was looked at and are not tuned. */
#ifndef T2_EPISODE_H
#define T2_EPISODE_H

#include <cstdint>
#include <vector>

#include "scenario.h"

namespace t2 {

constexpr int kHelpers = 10;          /* volunteers per episode */
constexpr int kCycles = 4;            /* decision cycles per episode */
constexpr int kFramesPerCycle = 2;    /* camera frames per cycle */
constexpr int kTicksPerFrame = 5;     /* 10 Hz world, 2 Hz cameras */
constexpr int kTicksPerCycle = kFramesPerCycle * kTicksPerFrame;
constexpr int kEgoId = 0;             /* helpers have ids 1..kHelpers */

/* Kinds of pedestrian placement (README: at least half are "anywhere"). */
enum class PedKind { Anywhere = 0, Crossing = 1, Sidewalk = 2 };

struct EpisodeInfo {
    int index = 0;
    uint64_t seed = 0;                /* the episode's own seed (from run seed and index) */
    double ego_speed_mps = 0;
    double visibility_m = 0;
    int density_level = 0;            /* index into kDensities */
    std::vector<PedKind> ped_kinds;   /* per pedestrian, scenario order */
};

/* Background loads of the channel (veh/m), drawn uniformly per episode. */
constexpr double kDensities[] = {0.05, 0.1, 0.15, 0.2, 0.25, 0.3};
constexpr int kNumDensities = sizeof kDensities / sizeof kDensities[0];

/* The episode seed: splitmix64 of the run seed and the index. */
uint64_t episode_seed(uint64_t run_seed, int index);

/* Draws episode `index` of the run seeded run_seed. The scenario has the
 * ego (id 0), helpers 1..10, 6-12 pedestrians, synchronized 2 Hz cameras on
 * a 10 Hz world, and lasts kCycles * kTicksPerCycle ticks. */
cpw::Scenario make_episode(uint64_t run_seed, int index, EpisodeInfo &info);

/* Road geometry shared by the generator and the region of interest. */
constexpr double kLaneWidthM = 3.5;
constexpr int kLanes = 3;
constexpr double kShoulderM = 2.0;
constexpr double kHalfCorridorM = kLanes * kLaneWidthM / 2 + kShoulderM; /* road + shoulders */
constexpr double kEgoStartS = 100.0;
constexpr double kRoiAheadM = 100.0;  /* region of interest: 0..this ahead of the ego camera */

} // namespace t2

#endif
