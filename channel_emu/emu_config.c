/* The live emulator's settings: the config table (name, type, range,
 * default, help), the defaults and the cross-field check. */
#include "emu_internal.h"

#include <stddef.h>
#include <math.h>

#include "cp_err.h"
#include "sl_events.h"

#define F(name, type, field, lo, hi, def, help) \
    {name, type, offsetof(sl_emu_cfg_t, field), lo, hi, def, help}
const cp_cfg_entry_t sl_emu_cfg_table[] = {
    F("bandwidth_mhz", CP_CFG_INT, bandwidth_mhz, 10, 20, "10", "channel bandwidth, 10 or 20 MHz"),
    F("subchannels", CP_CFG_INT, subchannels, 2, 4, "4", "S of the model: 2 or 4 (per 10 MHz)"),
    F("tx_power_dbm", CP_CFG_DOUBLE, tx_power_dbm, -10, 33, "20", "transmit power of every UE"),
    F("sensing_dbm", CP_CFG_DOUBLE, sensing_dbm, -130, -50, "-90.5", "P_sen: decoding floor and RSRP threshold"),
    F("sigma_db", CP_CFG_DOUBLE, sigma_db, 0, 20, "3", "log-normal shadowing sigma"),
    F("prob_keep", CP_CFG_DOUBLE, prob_keep, 0, 1, "0", "probResourceKeep"),
    F("reselect_after", CP_CFG_INT, reselect_after, 1, 9, "3", "unused reserved occurrences before release"),
    F("bg_density", CP_CFG_DOUBLE, bg_density, 0, 1, "0.1", "background vehicles per metre"),
    F("bg_road_m", CP_CFG_DOUBLE, bg_road_m, 200, 20000, "3000", "background road length around the first OBU"),
    F("bg_lanes", CP_CFG_INT, bg_lanes, 1, 8, "3", "background lanes"),
    F("bg_rate_hz", CP_CFG_DOUBLE, bg_rate_hz, 10, 50, "10", "background packet rate: 10, 20 or 50 Hz"),
    F("bg_packet_bytes", CP_CFG_INT, bg_packet_bytes, 1, 1400, "190", "background packet size"),
    F("bg_speed_mps", CP_CFG_DOUBLE, bg_speed_mps, 0, 60, "30", "background mean speed"),
    F("proc_delay_ms", CP_CFG_DOUBLE, proc_delay_ms, 0, 100, "0", "added after the last subframe of a packet"),
    F("obu_pdb_ms", CP_CFG_INT, obu_pdb_ms, 0, 100, "0",
      "OBU packet delay budget: T2 of their SPS windows, reselection at packet arrival (0 = T2 100, reselect any time)"),
    F("protect_peer", CP_CFG_BOOL, protect_peer, 0, 1, "true",
      "resource selections keep out of the subframes the addressee of the OBU's last unicast packet reserves"),
    F("perfect", CP_CFG_BOOL, perfect, 0, 1, "false", "deliver every packet, same timing, no losses"),
    F("seed", CP_CFG_INT, seed, 0, 9.2e18, "1", "PRNG seed (logged)"),
    F("stats_period_s", CP_CFG_DOUBLE, stats_period_s, 0.1, 60, "1", "LINK_STATS period"),
    F("rt_priority", CP_CFG_INT, rt_priority, 0, 99, "0", "SCHED_FIFO priority for the subframe clock, 0 = normal scheduling"),
    F("lcm_url", CP_CFG_STRING, lcm_url, 0, 0, "", "LCM provider URL, empty = LCM default"),
    F("log_level", CP_CFG_STRING, log_level, 0, 0, "info", "error, warn, info or debug"),
};
#undef F
const size_t sl_emu_cfg_table_n = sizeof sl_emu_cfg_table / sizeof sl_emu_cfg_table[0];

void sl_emu_cfg_default(sl_emu_cfg_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    (void)cp_config_defaults(sl_emu_cfg_table, sl_emu_cfg_table_n, cfg);
}

int sl_emu_rri_of_rate(double hz)
{
    return (int)lround(1000.0 / hz);
}

int sl_emu_cfg_check(const sl_emu_cfg_t *c, const char **why)
{
    const char *w = NULL;
    int rri = sl_emu_rri_of_rate(c->bg_rate_hz);
    if (c->bandwidth_mhz != 10 && c->bandwidth_mhz != 20)
        w = "bandwidth_mhz must be 10 or 20";
    else if (c->subchannels != 2 && c->subchannels != 4)
        w = "subchannels must be 2 or 4";
    else if (rri != 20 && rri != 50 && rri != 100)
        w = "bg_rate_hz must be 10, 20 or 50";
    else if (c->bg_density * c->bg_road_m > SL_EMU_MAX_BG)
        w = "bg_density * bg_road_m exceeds the background capacity (2048 vehicles)";
    else if (c->obu_pdb_ms != 0 && c->obu_pdb_ms < 20)
        w = "obu_pdb_ms must be 0 (none) or 20..100 (36.213's T2 range)";
    if (why)
        *why = w;
    return w ? CP_ERR_RANGE : CP_OK;
}
