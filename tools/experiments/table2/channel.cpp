/* Channel of the experiment (rules in channel.h). */
#include "channel.h"

#include <cmath>
#include <cstring>

#include <opencv2/imgproc.hpp>

extern "C" {
#include "cp_frame_fragment_t.h"
}

namespace t2 {

int LinkModel::init(std::string &err)
{
    tab_.clear();
    for (int i = 0; i < kNumDensities; ++i) {
        sl_analytical_cfg_t cfg;
        sl_analytical_cfg_default(&cfg);
        cfg.density_veh_per_m = kDensities[i];
        auto t = std::make_unique<sl_analytical_table_t>();
        const int rc = sl_analytical_table_init(t.get(), &cfg);
        if (rc < 0) {
            err = "analytical Mode 4 table at " + std::to_string(kDensities[i]) + " veh/m: " + cp_strerror(rc);
            return rc;
        }
        tab_.push_back(std::move(t));
    }
    return 0;
}

double LinkModel::slot_per(int lvl, double distance_m) const
{
    return sl_analytical_table_per(tab_.at(static_cast<std::size_t>(lvl)).get(), distance_m);
}

double LinkModel::fragment_loss(int lvl, double distance_m, int air_bytes) const
{
    const double n = std::ceil(8.0 * air_bytes / kSlotBits);
    return 1.0 - std::pow(1.0 - slot_per(lvl, distance_m), n);
}

int fragment_header_bytes()
{
    static_assert(sizeof(cp_frame_fragment_t) > CP_FRAG_MAX_PAYLOAD, "the payload is a fixed array");
    auto f = std::make_unique<cp_frame_fragment_t>();
    std::memset(f.get(), 0, sizeof *f);
    return cp_frame_fragment_t_encoded_size(f.get()) - CP_FRAG_MAX_PAYLOAD;
}

int64_t fragment_cost_bits(int air_bytes)
{
    const int64_t slot = static_cast<int64_t>(kSlotBits);
    const int64_t slots = (static_cast<int64_t>(air_bytes) * 8 + slot - 1) / slot;
    return (slots + kSubchannels - 1) / kSubchannels * kSubchannels * slot;
}

double crn_uniform(uint64_t run_seed, int episode, int helper, int tick, int frag)
{
    uint64_t z = run_seed ^ 0x243f6a8885a308d3ULL;
    for (uint64_t v : {static_cast<uint64_t>(episode), static_cast<uint64_t>(helper), static_cast<uint64_t>(tick),
                       static_cast<uint64_t>(frag)}) {
        z += v + 0x9e3779b97f4a7c15ULL;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
    }
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

FrameChannel::FrameChannel() = default;

FrameChannel::~FrameChannel()
{
    if (codec_ok_)
        jpeg_codec_fini(&codec_);
}

int FrameChannel::init(std::string &err)
{
    const int rc = jpeg_codec_init(&codec_);
    if (rc < 0) {
        err = std::string("JPEG codec: ") + cp_strerror(rc);
        return rc;
    }
    codec_ok_ = true;
    hdr_ = fragment_header_bytes();
    reasm_ = std::make_unique<reasm_t>();
    /* The frame closes when its last fragment is in or when poll passes its
     * timeout; the experiment polls once after every delivery. */
    reasm_init(reasm_.get(), &codec_, 1000 * 1000000LL, 500 * 1000000LL, &FrameChannel::on_done, this);
    return 0;
}

void FrameChannel::clear()
{
    sets_.clear();
}

const stripe_set_t *FrameChannel::stripes(int vehicle, int tick, int quality, const cv::Mat &bgr)
{
    auto key = std::make_tuple(vehicle, tick, quality);
    auto it = sets_.find(key);
    if (it != sets_.end())
        return it->second.get();
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    auto s = std::make_unique<stripe_set_t>();
    if (stripes_build(s.get(), &codec_, rgb.ptr<uint8_t>(0), rgb.cols, rgb.rows, kStripeRows, quality) != CP_OK)
        return nullptr;
    return (sets_[key] = std::move(s)).get();
}

namespace {

int64_t set_cost_bits(const stripe_set_t &s, int hdr)
{
    int64_t c = 0;
    for (int k = 0; k < s.n; ++k)
        c += fragment_cost_bits(hdr + s.len[k]);
    return c;
}

} // namespace

int64_t FrameChannel::frame_bits(int vehicle, int tick, const cv::Mat &bgr)
{
    const stripe_set_t *s = stripes(vehicle, tick, kNominalQuality, bgr);
    return s ? set_cost_bits(*s, hdr_) : 0;
}

Delivery FrameChannel::deliver(const LinkModel &link, uint64_t run_seed, const EpisodeInfo &ep, int vehicle,
                               int tick, double distance_m, int slots, const cv::Mat &bgr)
{
    const int hdr = hdr_;
    Delivery d;
    const int64_t budget = static_cast<int64_t>(kPeriodsPerFrame) * slots * static_cast<int64_t>(kSlotBits);
    const stripe_set_t *s = nullptr;
    for (int q : kQualities) {
        s = stripes(vehicle, tick, q, bgr);
        d.quality = q;
        if (s && set_cost_bits(*s, hdr) <= budget)
            break;
    }
    if (!s) {
        d.n_frag = 0;
        return d;
    }
    d.n_frag = s->n;
    int64_t left = budget;
    d.n_sent = 0;
    while (d.n_sent < s->n && fragment_cost_bits(hdr + s->len[d.n_sent]) <= left) {
        const int64_t a = hdr + s->len[d.n_sent];
        d.air_bytes += a;
        d.blocks += (a * 8 + static_cast<int64_t>(kSlotBits) - 1) / static_cast<int64_t>(kSlotBits);
        left -= fragment_cost_bits(hdr + s->len[d.n_sent++]);
    }
    for (int k = 0; k < s->n; ++k) {
        const bool lost = k >= d.n_sent || crn_uniform(run_seed, ep.index, vehicle, tick, k) <
                                               link.fragment_loss(ep.density_level, distance_m, hdr + s->len[k]);
        if (lost) {
            d.lost[static_cast<std::size_t>(k / 64)] |= 1ULL << (k % 64);
            ++d.n_lost;
        }
    }
    return d;
}

void FrameChannel::on_done(void *ctx, const reasm_frame_t *f, int64_t)
{
    auto *self = static_cast<FrameChannel *>(ctx);
    cv::Mat rgb(f->height, f->width, CV_8UC3, const_cast<uint8_t *>(f->rgb));
    cv::cvtColor(rgb, self->out_, cv::COLOR_RGB2BGR);
}

cv::Mat FrameChannel::reassemble(int vehicle, int tick, const Delivery &d, const cv::Mat &bgr)
{
    const stripe_set_t *s = stripes(vehicle, tick, d.quality, bgr);
    out_.release();
    if (!s || !d.any_received())
        return cv::Mat();
    auto f = std::make_unique<cp_frame_fragment_t>();
    const int64_t frame_id = next_frame_id_++;
    for (int k = 0; k < s->n; ++k) {
        if (d.lost[static_cast<std::size_t>(k / 64)] >> (k % 64) & 1ULL)
            continue;
        std::memset(f.get(), 0, sizeof *f);
        f->src_id = vehicle;
        f->dst_id = kEgoId;
        f->frame_id = frame_id;
        f->frag_index = static_cast<int16_t>(k);
        f->frag_count = static_cast<int16_t>(s->n);
        f->width = static_cast<int16_t>(s->width);
        f->height = static_cast<int16_t>(s->height);
        f->stripe_y = s->y[k];
        f->stripe_h = s->h[k];
        f->jpeg_quality = s->quality[k];
        f->payload_len = s->len[k];
        std::memcpy(f->payload, s->data[k], static_cast<std::size_t>(s->len[k]));
        now_ns_ += 1000;
        (void)reasm_fragment(reasm_.get(), f.get(), now_ns_);
    }
    now_ns_ += 2000 * 1000000LL;   /* past every timeout: a partial frame closes now */
    reasm_poll(reasm_.get(), now_ns_);
    return out_.clone();
}

} // namespace t2
