/* `cp-chemu --simulate`: the offline highway run of highway_sim.c (or, with
 * --analytical, the model of analytical.c) as a CSV of PDR and errors versus
 * distance, a summary with the MAD of eq. (35) against the model, and an
 * optional PNG (simulated over analytical) drawn by
 * tools/experiments/plot_sidelink.py. */
#ifndef SL_OFFLINE_H
#define SL_OFFLINE_H

/* Runs the offline mode; returns the process exit status (0, 1 on a run
 * failure, 2 on bad flags). */
int sl_offline_main(int argc, char **argv);

#endif /* SL_OFFLINE_H */
