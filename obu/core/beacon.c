#include "beacon.h"

#include <string.h>

void beacon_build(cp_beacon_t *b, const cp_vehicle_state_t *self, const beacon_info_t *info)
{
    memset(b, 0, sizeof *b);
    b->utime = info->utime;
    b->seq = info->seq;
    b->vehicle_id = info->vehicle_id;
    b->request_id = info->request_id;
    b->ego_id = info->request_id >= 0 ? info->ack_ego_id : -1;
    b->volunteer = (int8_t)(info->volunteer != 0);
    b->x = self->x;
    b->y = self->y;
    b->heading_rad = self->heading_rad;
    b->speed_mps = self->speed_mps;
    b->lane = self->lane;
    b->visual_range_m = info->visual_range_m;
    b->tx_power_dbm = info->tx_power_dbm;
    b->cbr = -1.0;                   /* not measured by the OBU */
    b->rx_pdr = info->link_expected > 0 ? (double)info->link_received / info->link_expected : -1.0;
    b->mean_delay_ms = info->mean_delay_ms;
    b->demand_bits = (int32_t)info->demand_bits;
    b->exposure_s = 0.01;
}
