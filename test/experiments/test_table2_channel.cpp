/* The experiment's channel: common random numbers are really shared (the
 * same helper, tick and allocation give byte-identical damaged frames, in
 * another FrameChannel too), another run seed gives other losses, lost
 * stripes are the reassembly's grey, the loss follows the Mode 4 model,
 * and the allocation rule lowers the quality or drops the tail. The frame
 * is a real cp-world render of an episode (synthetic silhouettes). */
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "channel.h"
#include "simulation.h"
#include "t2_test_util.h"

using namespace t2;

struct Fixture {
    LinkModel link;
    cpw::Scenario sc;
    EpisodeInfo info;
    cv::Mat frame;   /* helper 3's camera at tick 0 */
};
static Fixture *g;

static int setup(void **)
{
    g = new Fixture();
    std::string err;
    if (g->link.init(err) < 0) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return -1;
    }
    g->sc = make_episode(5, 2, g->info);
    cv::Mat rgba(120, 40, CV_8UC4, cv::Scalar(0, 0, 0, 0));
    cv::ellipse(rgba, cv::Point(20, 60), cv::Size(19, 59), 0, 0, 360, cv::Scalar(60, 70, 80, 255), -1);
    cpw::SpriteSet spr;
    spr.sprites.push_back(cpw::make_sprite(rgba));
    cpw::Simulation sim(g->sc, spr, g->sc.seed);
    std::vector<cpw::FrameRecord> recs;
    sim.render_cameras(recs);
    for (const auto &r : recs)
        if (r.vehicle_id == 3)
            g->frame = cv::imdecode(r.jpeg, cv::IMREAD_COLOR);
    return g->frame.empty() ? -1 : 0;
}

static int teardown(void **)
{
    delete g;
    return 0;
}

static void test_crn(void **)
{
    const double u = crn_uniform(1, 2, 3, 4, 5);
    assert_true(u >= 0 && u < 1);
    assert_true(u == crn_uniform(1, 2, 3, 4, 5));
    assert_true(u != crn_uniform(2, 2, 3, 4, 5));
    assert_true(u != crn_uniform(1, 3, 3, 4, 5));
    assert_true(u != crn_uniform(1, 2, 4, 4, 5));
    assert_true(u != crn_uniform(1, 2, 3, 5, 5));
    assert_true(u != crn_uniform(1, 2, 3, 4, 6));
    double s = 0;
    int below = 0;
    for (int k = 0; k < 20000; ++k) {
        const double v = crn_uniform(9, k / 100, 1 + k % 10, k % 7, k);
        s += v;
        below += v < 0.1;
    }
    assert_true(std::fabs(s / 20000 - 0.5) < 0.01);
    assert_true(std::fabs(below / 20000.0 - 0.1) < 0.01);
}

static void test_loss_model(void **)
{
    const int air = 1300;
    const double per = g->link.slot_per(1, 200.0);
    const double n = std::ceil(8.0 * air / kSlotBits);
    assert_true(n == 7);
    assert_true(std::fabs(g->link.fragment_loss(1, 200.0, air) - (1 - std::pow(1 - per, n))) < 1e-12);
    assert_true(g->link.fragment_loss(1, 50.0, air) < g->link.fragment_loss(1, 400.0, air));
    assert_true(g->link.fragment_loss(0, 300.0, air) < g->link.fragment_loss(5, 300.0, air)); /* more load */
    assert_true(fragment_cost_bits(100) == 4 * 1544);   /* one slot rounds up to S = 4 */
    assert_true(fragment_cost_bits(800) == 8 * 1544);   /* five slots -> two resources */
}

static bool equal_mats(const cv::Mat &a, const cv::Mat &b)
{
    return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

static void test_common_random_numbers(void **)
{
    FrameChannel a, b;
    std::string err;
    assert_int_equal(a.init(err), 0);
    assert_int_equal(b.init(err), 0);
    const double dist = 420.0;   /* far enough for several lost fragments */
    const Delivery da = a.deliver(g->link, 1, g->info, 3, 0, dist, 150, g->frame);
    /* Other work in between must not shift anything. */
    (void)b.deliver(g->link, 1, g->info, 4, 0, 80.0, 150, g->frame);
    const Delivery db = b.deliver(g->link, 1, g->info, 3, 0, dist, 150, g->frame);
    std::printf("# %d fragments, %d lost at %.0f m\n", da.n_frag, da.n_lost, dist);
    assert_true(da.n_lost > 0 && da.n_lost < da.n_frag);
    assert_true(da.lost == db.lost && da.quality == db.quality && da.n_sent == db.n_sent);
    const cv::Mat fa = a.reassemble(3, 0, da, g->frame), fb = b.reassemble(3, 0, db, g->frame);
    assert_false(fa.empty());
    assert_true(equal_mats(fa, fb));
    /* The same channel again gives the same bytes (the reassembly slot is reused). */
    assert_true(equal_mats(fa, a.reassemble(3, 0, da, g->frame)));
    /* Another run seed: other losses. */
    const Delivery dc = a.deliver(g->link, 2, g->info, 3, 0, dist, 150, g->frame);
    assert_false(dc.lost == da.lost);
    assert_false(equal_mats(fa, a.reassemble(3, 0, dc, g->frame)));
    /* Another helper at the same place: other draws. */
    const Delivery dd = a.deliver(g->link, 1, g->info, 5, 0, dist, 150, g->frame);
    assert_false(dd.lost == da.lost);
}

static void test_grey_stripes(void **)
{
    FrameChannel a;
    std::string err;
    assert_int_equal(a.init(err), 0);
    const Delivery d = a.deliver(g->link, 1, g->info, 3, 0, 420.0, 150, g->frame);
    const stripe_set_t *s = a.stripes(3, 0, d.quality, g->frame);
    assert_non_null(s);
    const cv::Mat img = a.reassemble(3, 0, d, g->frame);
    int lost_rows = 0;
    for (int k = 0; k < s->n; ++k) {
        const cv::Mat rows = img.rowRange(s->y[k], s->y[k] + s->h[k]);
        const bool lost = (d.lost[static_cast<std::size_t>(k / 64)] >> (k % 64)) & 1ULL;
        double mn, mx;
        cv::minMaxLoc(rows.reshape(1), &mn, &mx);
        if (lost) {
            assert_true(mn == 128 && mx == 128);
            lost_rows += s->h[k];
        } else {
            assert_false(mn == 128 && mx == 128);
            /* A received stripe is the stripe's JPEG: close to the camera frame. */
            assert_true(cv::norm(rows, g->frame.rowRange(s->y[k], s->y[k] + s->h[k]), cv::NORM_L1) /
                            static_cast<double>(rows.total() * 3) <
                        8.0);
        }
    }
    assert_true(lost_rows > 0);
}

static void test_allocation_rule(void **)
{
    FrameChannel a;
    std::string err;
    assert_int_equal(a.init(err), 0);
    const int64_t bits60 = a.frame_bits(3, 0, g->frame);
    const int enough = static_cast<int>(bits60 / (kPeriodsPerFrame * static_cast<int64_t>(kSlotBits))) + 1;
    Delivery d = a.deliver(g->link, 1, g->info, 3, 0, 10.0, enough, g->frame);
    assert_int_equal(d.quality, 60);
    assert_int_equal(d.n_sent, d.n_frag);
    /* Every allocation from 1 slot up: the quality is the highest whose
     * whole frame fits the budget; if none fits, quality 15 and the
     * longest prefix of fragments that fits; unsent fragments are lost. */
    const int hdr = fragment_header_bytes();
    int lowered = 0, truncated = 0;
    for (int slots = 1; slots <= enough; ++slots) {
        const int64_t budget = int64_t{kPeriodsPerFrame} * slots * static_cast<int64_t>(kSlotBits);
        int want_q = 15;
        for (int q : kQualities) {
            const stripe_set_t *s = a.stripes(3, 0, q, g->frame);
            int64_t cost = 0;
            for (int k = 0; k < s->n; ++k)
                cost += fragment_cost_bits(hdr + s->len[k]);
            if (cost <= budget) {
                want_q = q;
                break;
            }
        }
        const stripe_set_t *s = a.stripes(3, 0, want_q, g->frame);
        int want_sent = 0;
        for (int64_t left = budget; want_sent < s->n && fragment_cost_bits(hdr + s->len[want_sent]) <= left; ++want_sent)
            left -= fragment_cost_bits(hdr + s->len[want_sent]);
        d = a.deliver(g->link, 1, g->info, 3, 0, 10.0, slots, g->frame);
        assert_int_equal(d.quality, want_q);
        assert_int_equal(d.n_frag, s->n);
        assert_int_equal(d.n_sent, want_sent);
        for (int k = d.n_sent; k < d.n_frag; ++k)
            assert_true((d.lost[static_cast<std::size_t>(k / 64)] >> (k % 64)) & 1ULL);
        lowered += want_q < 60 && want_sent == s->n;
        truncated += want_sent < s->n;
    }
    assert_true(truncated > 0);
    d = a.deliver(g->link, 1, g->info, 3, 0, 10.0, 1, g->frame);   /* 1 slot: 5 x 1544 bits per frame */
    assert_int_equal(d.quality, 15);
    assert_true(d.n_sent < d.n_frag);
    std::printf("# %d allocations lowered the quality, %d dropped the tail\n", lowered, truncated);
    std::printf("# frame %lld bits at q60, %d slots carry it\n", static_cast<long long>(bits60), enough);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crn),
        cmocka_unit_test(test_loss_model),
        cmocka_unit_test(test_common_random_numbers),
        cmocka_unit_test(test_grey_stripes),
        cmocka_unit_test(test_allocation_rule),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
