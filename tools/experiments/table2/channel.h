/* The channel of the Table II experiment: what a helper's frame looks like
 * at the ego after the sidelink, with common random numbers.
 *
 * - Loss: the project's analytical Mode 4 model (channel_emu/model/sl_analytical.h)
 *   gives the packet error rate PER(d) of one sub-channel slot at the link
 *   distance d and the episode's background density. A fragment of air
 *   bytes A occupies n = ceil(8 A / slot_bits) slots and, like a multi-part
 *   packet in the emulator, survives only if every part does:
 *   p_frag = 1 - (1 - PER(d))^n (parts taken as independent).
 * - Common random numbers: fragment k of helper h's frame at tick t in
 *   episode e is lost iff u(seed, e, h, t, k) < p_frag, one uniform per
 *   (episode, helper, tick, fragment) from a counter-based hash, whoever
 *   selected the helper. Same helper, same allocation => same lost stripes.
 * - Allocation: w slots per 100 ms period carry a frame in the 5 periods
 *   until the next frame (2 Hz): budget = 5 w slot_bits. The frame is cut
 *   into stripes at the highest quality of 60, 45, 30, 15 whose cost (each
 *   fragment rounded up to whole S-sub-channel resources, as the helper
 *   counts it) fits the budget; if none fits, the stripes at quality 15 go
 *   in index order while the budget lasts and the rest are lost.
 * - Damage: the received fragments go through the OBU's own reassembly
 *   (obu/core/reassembly.c), which leaves lost stripes mid-grey. */
#ifndef T2_CHANNEL_H
#define T2_CHANNEL_H

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/core.hpp>

#include "c_deps.h"
#include "episode.h"

namespace t2 {

constexpr int kNominalQuality = 60;     /* obu stream_quality default */
constexpr int kStripeRows = 16;         /* obu stripe_rows default */
constexpr int kSubchannels = 4;         /* S */
constexpr double kSlotBits = 1544;      /* MCS 9, 10 RBs */
constexpr double kPeriodS = 0.1;        /* grant period */
constexpr int kPeriodsPerFrame = 5;     /* 2 Hz camera, 100 ms periods */
constexpr int kRbSlots = 300;           /* obu rb_slots default */
constexpr int kQualities[] = {60, 45, 30, 15};

/* The model's PER tables, one per background density of episode.h. */
class LinkModel {
public:
    /* Builds the tables (about 0.1 s each). Returns 0 or a negative cp_err_t. */
    int init(std::string &err);
    /* PER of one slot at distance d for density level lvl. */
    double slot_per(int lvl, double distance_m) const;
    /* Loss probability of a fragment of air_bytes. */
    double fragment_loss(int lvl, double distance_m, int air_bytes) const;

private:
    std::vector<std::unique_ptr<sl_analytical_table_t>> tab_;
};

/* Bytes of a fragment message besides its payload (the LCM fields). */
int fragment_header_bytes();
/* Budget bits of one fragment as the helper counts it (whole resources). */
int64_t fragment_cost_bits(int air_bytes);

/* The common random number of (run seed, episode, helper, tick, fragment). */
double crn_uniform(uint64_t run_seed, int episode, int helper, int tick, int frag);

using LostMask = std::array<uint64_t, CP_MAX_FRAGMENTS / 64>;
static_assert(CP_MAX_FRAGMENTS % 64 == 0, "the lost mask is whole 64-bit words");

/* What one helper frame became on the way. */
struct Delivery {
    int quality = kNominalQuality;
    int n_frag = 0;
    int n_sent = 0;           /* fragments [0, n_sent) went on the air */
    int n_lost = 0;           /* of all n_frag (unsent count as lost) */
    int64_t air_bytes = 0;    /* of the fragments sent */
    int64_t blocks = 0;       /* sub-channel slots they occupy, ceil(8 A / slot_bits) each */
    LostMask lost{};
    bool any_received() const { return n_lost < n_frag; }
};

/* Encodes, plans and damages helper frames; one per worker thread (it owns
 * the JPEG codec, the stripe sets and an OBU reassembly context). */
class FrameChannel {
public:
    FrameChannel();
    ~FrameChannel();
    FrameChannel(const FrameChannel &) = delete;
    FrameChannel &operator=(const FrameChannel &) = delete;
    int init(std::string &err);

    /* Forgets the stripe sets of the previous episode. */
    void clear();
    /* Stripes of (vehicle, tick) at quality, cut from its BGR frame (cached). */
    const stripe_set_t *stripes(int vehicle, int tick, int quality, const cv::Mat &bgr);
    /* Frame bits on the air at the nominal quality (for the demand). */
    int64_t frame_bits(int vehicle, int tick, const cv::Mat &bgr);

    /* Decides the quality, sent and lost fragments for w slots per period. */
    Delivery deliver(const LinkModel &link, uint64_t run_seed, const EpisodeInfo &ep, int vehicle, int tick,
                     double distance_m, int slots, const cv::Mat &bgr);
    /* The frame the ego reassembles (BGR, lost rows grey); empty Mat when
     * nothing arrived. */
    cv::Mat reassemble(int vehicle, int tick, const Delivery &d, const cv::Mat &bgr);

private:
    static void on_done(void *ctx, const reasm_frame_t *f, int64_t now_ns);
    jpeg_codec_t codec_{};
    bool codec_ok_ = false;
    std::unique_ptr<reasm_t> reasm_;
    std::vector<uint8_t> rgb_;
    std::map<std::tuple<int, int, int>, std::unique_ptr<stripe_set_t>> sets_;
    cv::Mat out_;
    int64_t next_frame_id_ = 1;
    int64_t now_ns_ = 0;
    int hdr_ = 0;
};

} // namespace t2

#endif
