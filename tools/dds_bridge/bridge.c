/* cp-dds-bridge core (bridge.h). One thread: select() on the LCM socket and
 * the wake pipe (wake.h), LCM handlers convert and dds_write, the DDS drain
 * takes loaned samples and lcm_publish()es them from the bridge's own
 * encode buffer. No allocation per message for the fixed-size types: the
 * converters work in the bridge's scratch and the readers' loans are
 * returned and reused by Cyclone. */
#define _POSIX_C_SOURCE 200809L
#include "bridge.h"

#include <errno.h>
#include <string.h>
#include <sys/select.h>

#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "qos.h"

/* Per-message warnings are logged for the 1st, 2nd, 4th, 8th ... occurrence
 * of their counter, so a malformed stream cannot flood the log; the
 * counters themselves are exact. */
static int log_nth(int64_t n)
{
    return n > 0 && (n & (n - 1)) == 0;
}

static void on_lcm(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    cpb_route_state_t *r = user;
    cpb_bridge_t *b = r->b;
    const int len = (int)rbuf->data_size;
    (void)channel;
    if ((r->cfg.dir & CPB_DDS_TO_LCM) && cpb_loop_is_echo(&r->guard, rbuf->data, len, b->now)) {
        b->cnt.loops_suppressed++;
        return;
    }
    const cpb_type_t *t = r->cfg.type;
    int rc = t->lcm_to_dds(rbuf->data, len, &b->sample, &b->scratch);
    if (rc != CP_OK) {
        if (log_nth(++b->cnt.conversion_errors))
            CP_WARN(CPB_EV_CONVERT, "%s: %d-byte message is not a valid %s (%s; %lld so far)",
                    r->cfg.channel, len, t->lcm_type, cp_strerror(rc),
                    (long long)b->cnt.conversion_errors);
        return;
    }
    dds_return_t w = dds_write(r->writer, &b->sample);
    if (t->release)
        t->release(&b->sample, &b->scratch);
    if (w != DDS_RETCODE_OK) {
        if (log_nth(++b->cnt.dropped))
            CP_WARN(CPB_EV_WRITE, "%s: dds_write to %s failed: %s (%lld dropped so far)",
                    r->cfg.channel, r->cfg.topic, dds_strretcode(w), (long long)b->cnt.dropped);
        return;
    }
    b->cnt.lcm_to_dds++;
}

/* Forwards one DDS sample of route r into LCM. */
static void forward_sample(cpb_bridge_t *b, cpb_route_state_t *r, const void *sample)
{
    const cpb_type_t *t = r->cfg.type;
    int n = t->dds_to_lcm(sample, b->buf, (int)sizeof b->buf, &b->scratch);
    if (n < 0) {
        if (log_nth(++b->cnt.conversion_errors))
            CP_WARN(CPB_EV_CONVERT, "%s: sample does not convert to %s (%s; %lld so far)",
                    r->cfg.topic, t->lcm_type, cp_strerror(n), (long long)b->cnt.conversion_errors);
        return;
    }
    if (r->cfg.dir & CPB_LCM_TO_DDS)
        cpb_loop_note(&r->guard, b->buf, n, b->now);
    if (lcm_publish(b->lc, r->cfg.channel, b->buf, (unsigned int)n) != 0) {
        if (log_nth(++b->cnt.dropped))
            CP_WARN(CPB_EV_PUBLISH, "%s: lcm_publish of %d bytes failed (%lld dropped so far)",
                    r->cfg.channel, n, (long long)b->cnt.dropped);
        return;
    }
    b->cnt.dds_to_lcm++;
}

/* Logs a change in the number of remote readers of a writer. */
static void check_matched(cpb_route_state_t *r)
{
    dds_publication_matched_status_t st;
    if (r->writer <= 0 || dds_get_publication_matched_status(r->writer, &st) != DDS_RETCODE_OK)
        return;
    if ((int32_t)st.current_count != r->matched) {
        r->matched = (int32_t)st.current_count;
        CP_INFO(CPB_EV_MATCHED, "%s -> %s: matched %d remote reader(s)", r->cfg.channel,
                r->cfg.topic, r->matched);
    }
}

int cpb_bridge_drain_dds(cpb_bridge_t *b, cp_mono_ns_t now)
{
    int total = 0;
    b->now = now;
    for (int i = 0; i < b->n_routes; i++) {
        cpb_route_state_t *r = &b->routes[i];
        check_matched(r);
        if (r->reader <= 0)
            continue;
        for (;;) {
            void *ptrs[CPB_TAKE_BATCH] = { NULL };
            dds_sample_info_t si[CPB_TAKE_BATCH];
            dds_return_t n = dds_take(r->reader, ptrs, si, CPB_TAKE_BATCH, CPB_TAKE_BATCH);
            if (n < 0) {
                CP_WARN(CPB_EV_LOST, "%s: dds_take failed: %s", r->cfg.topic, dds_strretcode(n));
                break;
            }
            for (int k = 0; k < n; k++)
                if (si[k].valid_data)
                    forward_sample(b, r, ptrs[k]);
            if (n > 0)
                (void)dds_return_loan(r->reader, ptrs, n);
            total += n;
            if (n < CPB_TAKE_BATCH)
                break;
        }
    }
    return total;
}

int cpb_bridge_step(cpb_bridge_t *b, cp_mono_ns_t now, cp_mono_ns_t deadline,
                    const volatile sig_atomic_t *stop)
{
    const int lfd = lcm_get_fileno(b->lc), wfd = b->wake.fd[0];
    const int64_t before = b->cnt.lcm_to_dds + b->cnt.dds_to_lcm + b->cnt.loops_suppressed +
                           b->cnt.dropped + b->cnt.conversion_errors;
    if (stop && *stop)
        return 0;
    cp_mono_ns_t left = deadline > now ? deadline - now : 0;
    struct timeval tv = { (time_t)(left / CP_NS_PER_S), (suseconds_t)((left % CP_NS_PER_S) / 1000) };
    fd_set rd;
    FD_ZERO(&rd);
    FD_SET(lfd, &rd);
    FD_SET(wfd, &rd);
    int sel = select((lfd > wfd ? lfd : wfd) + 1, &rd, NULL, NULL, &tv);
    if (sel < 0)
        return errno == EINTR ? 0 : CP_ERR_IO;
    b->now = now;
    if (sel > 0 && FD_ISSET(wfd, &rd)) {
        cpb_wake_drain(&b->wake);
        (void)cpb_bridge_drain_dds(b, now);
    }
    if (sel > 0 && FD_ISSET(lfd, &rd) && lcm_handle(b->lc) != 0)
        return CP_ERR_IO;
    return (int)(b->cnt.lcm_to_dds + b->cnt.dds_to_lcm + b->cnt.loops_suppressed + b->cnt.dropped +
                 b->cnt.conversion_errors - before);
}

/* Adds the DDS-side counts that Cyclone keeps as statuses. */
static void collect_dds_counts(cpb_bridge_t *b)
{
    for (int i = 0; i < b->n_routes; i++) {
        cpb_route_state_t *r = &b->routes[i];
        if (r->reader > 0) {
            dds_requested_deadline_missed_status_t dm;
            if (dds_get_requested_deadline_missed_status(r->reader, &dm) == DDS_RETCODE_OK &&
                dm.total_count_change > 0) {
                b->cnt.deadline_missed += dm.total_count_change;
                CP_WARN(CPB_EV_DEADLINE, "%s: %u requested deadline(s) missed", r->cfg.topic,
                        dm.total_count_change);
            }
            dds_sample_lost_status_t sl;
            if (dds_get_sample_lost_status(r->reader, &sl) == DDS_RETCODE_OK && sl.total_count > r->lost_seen) {
                b->cnt.dropped += sl.total_count - r->lost_seen;
                CP_WARN(CPB_EV_LOST, "%s: %lld sample(s) lost", r->cfg.topic,
                        (long long)(sl.total_count - r->lost_seen));
                r->lost_seen = sl.total_count;
            }
            dds_requested_incompatible_qos_status_t iq;
            if (dds_get_requested_incompatible_qos_status(r->reader, &iq) == DDS_RETCODE_OK &&
                iq.total_count > r->incompatible_seen) {
                r->incompatible_seen = iq.total_count;
                CP_WARN(CPB_EV_QOS, "%s: a remote writer has incompatible QoS (policy %u)",
                        r->cfg.topic, iq.last_policy_id);
            }
        }
        if (r->writer > 0) {
            dds_offered_deadline_missed_status_t om;
            if (dds_get_offered_deadline_missed_status(r->writer, &om) == DDS_RETCODE_OK &&
                om.total_count_change > 0) {
                b->cnt.deadline_missed += om.total_count_change;
                CP_WARN(CPB_EV_DEADLINE, "%s: %u offered deadline(s) missed", r->cfg.topic,
                        om.total_count_change);
            }
            check_matched(r);
        }
    }
}

cp_mono_ns_t cpb_bridge_next_tick(const cpb_bridge_t *b)
{
    return b->next_status;
}

int cpb_bridge_tick(cpb_bridge_t *b, cp_mono_ns_t now, cp_wall_us_t wall)
{
    if (now < b->next_status)
        return 0;
    b->next_status += b->status_period;
    if (b->next_status <= now) /* far behind: skip, do not burst */
        b->next_status = now + b->status_period;
    collect_dds_counts(b);
    if (b->status_channel[0] == '\0')
        return 1;
    cp_bridge_status_t st;
    cpb_counters_report(&b->cnt, b->n_routes, b->status_seq++, wall, &st);
    int rc = CP_PUBLISH(b->lc, b->status_channel, cp_bridge_status_t, &st, b->status_buf,
                        sizeof b->status_buf);
    if (rc != CP_OK)
        CP_WARN(CPB_EV_STATUS, "%s: status publish failed: %s", b->status_channel, cp_strerror(rc));
    return 1;
}

static int open_route(cpb_bridge_t *b, cpb_route_state_t *r)
{
    r->topic = dds_create_topic(b->participant, r->cfg.type->desc, r->cfg.topic, NULL, NULL);
    if (r->topic < 0) {
        CP_ERROR(CPB_EV_ROUTE, "%s: dds_create_topic: %s", r->cfg.topic, dds_strretcode(r->topic));
        return CP_ERR_STATE;
    }
    dds_qos_t *q = cpb_qos_create(&r->cfg);
    if (!q)
        return CP_ERR_FULL;
    int rc = CP_OK;
    if (r->cfg.dir & CPB_LCM_TO_DDS) {
        r->writer = dds_create_writer(b->participant, r->topic, q, b->listener);
        if (r->writer < 0) {
            CP_ERROR(CPB_EV_ROUTE, "%s: dds_create_writer: %s", r->cfg.topic, dds_strretcode(r->writer));
            rc = CP_ERR_STATE;
        }
    }
    if (rc == CP_OK && (r->cfg.dir & CPB_DDS_TO_LCM)) {
        r->reader = dds_create_reader(b->participant, r->topic, q, b->listener);
        if (r->reader < 0) {
            CP_ERROR(CPB_EV_ROUTE, "%s: dds_create_reader: %s", r->cfg.topic, dds_strretcode(r->reader));
            rc = CP_ERR_STATE;
        }
    }
    dds_delete_qos(q);
    if (rc != CP_OK)
        return rc;
    if (r->cfg.dir & CPB_LCM_TO_DDS) {
        r->sub = lcm_subscribe(b->lc, r->cfg.channel, on_lcm, r);
        if (!r->sub) {
            CP_ERROR(CPB_EV_ROUTE, "%s: lcm_subscribe failed", r->cfg.channel);
            return CP_ERR_STATE;
        }
    }
    CP_INFO(CPB_EV_ROUTE, "route %s <-> %s (%s, %s, %s, history %d, deadline %lld ms)",
            r->cfg.channel, r->cfg.topic, r->cfg.type->name, cpb_dir_name(r->cfg.dir),
            r->cfg.reliable ? "reliable" : "best_effort", r->cfg.history, r->cfg.deadline_ms);
    return CP_OK;
}

int cpb_bridge_init(cpb_bridge_t *b, const cpb_routes_t *rt, lcm_t *lc, dds_entity_t participant,
                    const char *status_channel, cp_mono_ns_t status_period, cp_mono_ns_t now)
{
    memset(b, 0, sizeof *b);
    b->wake.fd[0] = b->wake.fd[1] = -1;
    if (!lc || participant <= 0 || !rt || rt->n < 0 || rt->n > CPB_MAX_ROUTES || status_period <= 0 ||
        strlen(status_channel) >= sizeof b->status_channel)
        return CP_ERR_ARG;
    b->lc = lc;
    b->participant = participant;
    (void)snprintf(b->status_channel, sizeof b->status_channel, "%s", status_channel);
    b->status_period = status_period;
    b->next_status = now + status_period;
    b->now = now;
    int rc = cpb_wake_open(&b->wake);
    if (rc != CP_OK)
        return rc;
    b->listener = cpb_wake_listener(&b->wake);
    if (!b->listener) {
        cpb_bridge_fini(b);
        return CP_ERR_FULL;
    }
    for (int i = 0; i < rt->n; i++) {
        cpb_route_state_t *r = &b->routes[i];
        r->cfg = rt->r[i];
        r->b = b;
        cpb_loop_init(&r->guard);
        b->n_routes = i + 1;
        if ((rc = open_route(b, r)) != CP_OK) {
            cpb_bridge_fini(b);
            return rc;
        }
    }
    return CP_OK;
}

void cpb_bridge_fini(cpb_bridge_t *b)
{
    for (int i = 0; i < b->n_routes; i++) {
        cpb_route_state_t *r = &b->routes[i];
        if (r->sub)
            (void)lcm_unsubscribe(b->lc, r->sub);
        /* Deleting the topic deletes nothing else; readers and writers
         * first, so no listener runs on a half-deleted route. */
        if (r->reader > 0)
            (void)dds_delete(r->reader);
        if (r->writer > 0)
            (void)dds_delete(r->writer);
        if (r->topic > 0)
            (void)dds_delete(r->topic);
        memset(r, 0, sizeof *r);
    }
    b->n_routes = 0;
    if (b->listener) {
        dds_delete_listener(b->listener);
        b->listener = NULL;
    }
    cpb_wake_close(&b->wake);
}
