/* cp-obu configuration: one table (obu_config.c) with name, type, range,
 * default and help for every setting; `cp-obu --help` prints it. Text
 * settings that select behaviour are parsed once into enums (obu_config_resolve),
 * never compared per message. */
#ifndef OBU_CONFIG_H
#define OBU_CONFIG_H

#include <stddef.h>

#include "cp_config.h"
#include "select.h"

typedef enum { OBU_ROLE_HELPER = 0, OBU_ROLE_EGO = 1 } obu_role_t;
typedef enum { OBU_HELP_ALWAYS = 0, OBU_HELP_VISIBILITY, OBU_HELP_DETECTIONS } obu_help_mode_t;
/* What a granted helper sends: its frames, or object lists (docs/object_lists.md). */
typedef enum { OBU_SHARE_FRAMES = 0, OBU_SHARE_OBJECTS } obu_share_t;

typedef struct {
    /* common */
    char log_level[CP_CFG_STRING_MAX];
    long long beacon_period_ms;
    double tx_power_dbm;
    double visual_range_m;       /* fallback visual range estimate */
    int visibility_from_gt;      /* use GT_<id>.visibility_m as a fog sensor */
    long long silent_ms;         /* a neighbour unheard this long is gone */
    long long seed;
    /* helper */
    int volunteer;
    long long stream_quality;    /* starting JPEG quality of streamed stripes */
    long long stream_scale;      /* decode camera frames at 1/scale (1, 2, 4) */
    long long stripe_rows;       /* rows per fragment stripe (halved when too big) */
    double base_delay_ms;        /* delay estimate floor reported in Acks */
    long long max_frame_age_ms;  /* a frame in flight longer is replaced by a newer one */
    long long stream_latency_ms; /* the demand asks for a frame on the air within this */
    char share[CP_CFG_STRING_MAX]; /* frames or objects */
    long long demand_bits;       /* bits per grant period, before a frame was measured */
    /* ego */
    long long cycle_ms;          /* selection cycle */
    long long ack_window_ms;     /* how long Acks are collected */
    long long deadline_us;       /* decision deadline after the window closes */
    long long solver_budget_us;  /* GA budget inside the deadline */
    long long max_helpers;       /* M */
    double switch_margin;        /* keep last cycle's helpers unless the new set is this much better */
    char help_mode[CP_CFG_STRING_MAX];
    double help_visibility_m;    /* help when the own range is below this */
    long long help_min_detections;
    char algo[CP_CFG_STRING_MAX];
    char alloc[CP_CFG_STRING_MAX];
    long long ga_pop;
    long long ga_generations;
    long long rb_slots;          /* sub-channel slots per grant period for helpers */
    long long slot_bits;
    long long grant_period_ms;
    long long grant_validity_ms;
    int channel_aware;
    char coverage[CP_CFG_STRING_MAX];
    double decay_per_m;
    double max_delay_ms;
    double prior_weight;         /* beacons the analytical prior is worth */
    double link_memory;          /* beacons the loss evidence remembers */
    long long frame_timeout_ms;  /* reassembly timeout after the first fragment */
    long long frame_idle_ms;     /* close a frame no fragment reached for this long */
    long long helper_lost_ms;    /* a granted helper unheard this long is replaced at once (0: off) */
    int request_fallback;        /* no Ack heard: decide from the request in force */
    long long out_jpeg_quality;  /* re-encoding of reassembled frames */
    char instance_dir[CP_CFG_STRING_MAX]; /* dump each cycle's instance here ("" = off) */
    /* selection objective and the need mode's inputs (docs/selection.md section 11) */
    char objective[CP_CFG_STRING_MAX];    /* need or paper */
    double need_ahead_m;         /* grid length ahead of the ego camera */
    double need_road_half_m;     /* grid half-width about the road's centre line */
    double need_cell_m;          /* grid cell side */
    double need_base_density;    /* pedestrians per m^2 anywhere on the grid */
    char need_sidewalks[CP_CFG_STRING_MAX]; /* "lo:hi:density,...": bands in world y */
    char need_crossings[CP_CFG_STRING_MAX]; /* "lo:hi:density,...": bands in world x */
    double need_hfov_deg;        /* every camera's field of view (beacons do not carry it) */
    long long need_sighting_max_age_ms; /* fused objects older are not sightings */
    long long need_delivery_window_ms;  /* frames closed this recently give the delivery */
    /* sidelink prior (analytical Mode 4 model) */
    double sl_density;           /* vehicles per metre */
    double sl_rate_hz;
    long long sl_subchannels;
    /* over-the-air security (obu_sec.h, docs/security.md) */
    int sec_enable;
    char sec_dir[CP_CFG_STRING_MAX];     /* ca.cert, <id>.key.pem, <id>.cert */
    long long sec_freshness_ms;
    long long sec_cert_period_ms;
} obu_config_t;

extern const cp_cfg_entry_t obu_config_table[];
extern const size_t obu_config_table_len;

/* Enums resolved from the text settings. */
typedef struct {
    int log_level;
    obu_help_mode_t help_mode;
    obu_share_t share;
    int algo;      /* sel_algo_t */
    int alloc;     /* sel_alloc_t */
    int coverage;  /* sel_coverage_t */
    int objective; /* sel_objective_t */
    int auto_algo; /* algo "auto": exact in need mode up to OBU_AUTO_EXACT_MAX candidates, else GA */
    int n_sidewalks, n_crossings;
    sel_band_t sidewalks[SEL_MAX_SIDEWALKS];  /* world y */
    sel_band_t crossings[SEL_MAX_CROSSINGS];  /* world x */
} obu_resolved_t;

/* Feasible candidates up to which "auto" solves the need mode exactly
 * (branch and bound; docs/selection.md section 7, obu/README.md). */
#define OBU_AUTO_EXACT_MAX 16

/* Returns 0, or a negative cp_err_t with a one-line reason in err. */
int obu_config_resolve(const obu_config_t *c, obu_resolved_t *r, char *err, size_t errlen);

#endif
