/* cp_link_stats_t <-> cpobu_msgs::msg::dds_::LinkStats_. */
#include <string.h>

#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__LinkStats_ dds_stats_t;

_Static_assert(CP_LINK_STATS_T_MAX_LINKS == cpobu_msgs_msg_MAX_LINKS, "MAX_LINKS");

#define LINK_STATS()                                                          \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(period_s); CPB_COPY(cbr);    \
        CPB_COPY(n_background); CPB_COPY(rx_malformed);                       \
        CPB_COPY(rx_unknown_sender); CPB_COPY(late_p50_us);                   \
        CPB_COPY(late_p99_us); CPB_COPY(late_max_us); CPB_COPY(n_links);      \
        for (int i = 0; i < cpobu_msgs_msg_MAX_LINKS; i++) {                  \
            out->links[i].tx_id = in->links[i].tx_id;                         \
            out->links[i].rx_id = in->links[i].rx_id;                         \
            out->links[i].distance_m = in->links[i].distance_m;               \
            out->links[i].sent = in->links[i].sent;                           \
            out->links[i].delivered = in->links[i].delivered;                 \
            out->links[i].lost_hd = in->links[i].lost_hd;                     \
            out->links[i].lost_sen = in->links[i].lost_sen;                   \
            out->links[i].lost_pro = in->links[i].lost_pro;                   \
            out->links[i].lost_col = in->links[i].lost_col;                   \
        }                                                                     \
    } while (0)

int cpb_link_stats_to_dds(const cp_link_stats_t *in, dds_stats_t *out)
{
    if (cpb_check_count(in->n_links, cpobu_msgs_msg_MAX_LINKS))
        return CP_ERR_RANGE;
    LINK_STATS();
    return CP_OK;
}

int cpb_link_stats_to_lcm(const dds_stats_t *in, cp_link_stats_t *out)
{
    if (cpb_check_count(in->n_links, cpobu_msgs_msg_MAX_LINKS))
        return CP_ERR_RANGE;
    LINK_STATS();
    return CP_OK;
}
