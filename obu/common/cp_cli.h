/* One command line for every daemon, built on its config table
 * (cp_config.h). Every daemon accepts the same five options:
 *
 *   --help              usage, the daemon's own options, the settings table
 *   --config FILE       "key = value" lines; every --config is applied first,
 *                       in the order given, wherever it stands
 *   --set KEY=VALUE     one setting, applied after the files, in order
 *   --lcm-url URL       the LCM URL (the table's lcm_url key, or cli.lcm_url)
 *   --print-config      after parsing and checking, print every setting, exit 0
 *
 * plus its own options (cp_cli_opt_t). An option with a key is a named
 * --set: "--seed 7" is "--set seed=7", applied in order with the --set
 * options (a switch, arg NULL, sets its bool key to true). An option without
 * a key goes to the daemon's on_option callback (values that are not
 * settings, such as a vehicle id). Once every option is applied, check()
 * validates the whole (required options, cross-field rules).
 *
 * Use, in a main:
 *
 *   static const cp_cli_opt_t opts[] = {
 *       {"--id", NULL, "N", "vehicle id (required)"},
 *       {"--seed", "seed", "N", "same as --set seed=N"},
 *   };
 *   cp_cli_t cli = {.prog = "cp-x", .synopsis = "--id N [options]",
 *                   .about = "What cp-x does, one line.",
 *                   .table = x_config_table, .n_table = x_config_table_len, .cfg = &cfg,
 *                   .opts = opts, .n_opts = 2, .on_option = on_opt, .ctx = &args,
 *                   .check = check};
 *   int rc = cp_cli_parse(&cli, argc, argv);   (cfg holds its defaults already)
 *   if (rc != CP_CLI_RUN)
 *       return rc;                             (0 after --help, 2 on an error)
 *
 * Errors are one line on stderr, "prog: reason", and exit code 2. */
#ifndef CP_CLI_H
#define CP_CLI_H

#include <stddef.h>

#include "cp_config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const char *flag;   /* "--seed" */
    const char *key;    /* the setting it sets, or NULL: passed to on_option */
    const char *arg;    /* what the value is, for --help ("N", "FILE"); NULL: a switch */
    const char *help;
} cp_cli_opt_t;

typedef struct {
    const char *prog;                /* "cp-obu" */
    const char *synopsis;            /* after "usage: prog " */
    const char *about;               /* one or more lines, or NULL */
    const cp_cfg_entry_t *table;
    size_t n_table;
    void *cfg;                       /* the struct the table describes, defaults applied */
    const cp_cli_opt_t *opts;        /* the daemon's own options */
    size_t n_opts;
    /* An option without a key, in command-line order (value NULL for a
     * switch). Returns 0, or -1 with a one-line reason in err. */
    int (*on_option)(void *ctx, const char *flag, const char *value, char *err, size_t errlen);
    /* After every option: returns 0, or -1 with a one-line reason. */
    int (*check)(void *ctx, char *err, size_t errlen);
    /* --print-config: what the daemon prints after its settings (NULL: nothing). */
    void (*print_more)(void *ctx, FILE *out);
    void *ctx;
    /* Where --lcm-url goes when the table has no lcm_url key (NULL: the
     * daemon takes no LCM URL). */
    char *lcm_url;
    size_t lcm_url_size;
} cp_cli_t;

enum { CP_CLI_RUN = -1 };

/* Returns CP_CLI_RUN (go on), or the exit code: 0 after --help or
 * --print-config, 2 after an error (reported on stderr). */
int cp_cli_parse(const cp_cli_t *cli, int argc, char **argv);
/* Prints the usage, the options and the settings table. */
void cp_cli_usage(const cp_cli_t *cli, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* CP_CLI_H */
