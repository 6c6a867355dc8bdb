#include "cp_cli.h"

#include <stdio.h>
#include <string.h>

#include "cp_err.h"

static const cp_cli_opt_t *own_option(const cp_cli_t *cli, const char *flag)
{
    for (size_t i = 0; i < cli->n_opts; i++)
        if (!strcmp(cli->opts[i].flag, flag))
            return &cli->opts[i];
    return NULL;
}

static int table_has(const cp_cli_t *cli, const char *key)
{
    for (size_t i = 0; i < cli->n_table; i++)
        if (!strcmp(cli->table[i].name, key))
            return 1;
    return 0;
}

static int fail(const cp_cli_t *cli, const char *what, const char *why)
{
    if (what)
        (void)fprintf(stderr, "%s: %s: %s\n", cli->prog, what, why);
    else
        (void)fprintf(stderr, "%s: %s\n", cli->prog, why);
    return 2;
}

void cp_cli_usage(const cp_cli_t *cli, FILE *out)
{
    (void)fprintf(out, "usage: %s %s\n", cli->prog, cli->synopsis ? cli->synopsis : "[options]");
    if (cli->about)
        (void)fprintf(out, "%s\n", cli->about);
    (void)fprintf(out, "\noptions:\n");
    for (size_t i = 0; i < cli->n_opts; i++) {
        const cp_cli_opt_t *o = &cli->opts[i];
        char head[64];
        (void)snprintf(head, sizeof head, "%s%s%s", o->flag, o->arg ? " " : "", o->arg ? o->arg : "");
        (void)fprintf(out, "  %-24s %s\n", head, o->help);
    }
    (void)fprintf(out, "  %-24s %s\n", "--config FILE", "settings file (\"key = value\" lines), applied first");
    (void)fprintf(out, "  %-24s %s\n", "--set KEY=VALUE", "one setting, applied after the files, in order");
    if (cli->lcm_url || table_has(cli, "lcm_url"))
        (void)fprintf(out, "  %-24s %s\n", "--lcm-url URL", "LCM URL (default: $LCM_DEFAULT_URL or LCM's)");
    (void)fprintf(out, "  %-24s %s\n", "--print-config", "print the effective settings and exit");
    (void)fprintf(out, "  %-24s %s\n", "--help", "this text");
    if (cli->n_table) {
        (void)fprintf(out, "\nsettings (--set KEY=VALUE or a --config file):\n");
        cp_config_print_help(cli->table, cli->n_table, out);
    }
}

/* Pass 1: --help wins over everything; every --config is loaded. */
static int load_files(const cp_cli_t *cli, int argc, char **argv, int *help)
{
    char err[320];
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            *help = 1;
            return 0;
        }
        if (strcmp(argv[i], "--config") != 0)
            continue;
        if (i + 1 >= argc)
            return fail(cli, "--config", "needs a file");
        if (cp_config_load(cli->table, cli->n_table, cli->cfg, argv[++i], err, sizeof err) != CP_OK)
            return fail(cli, NULL, err);
    }
    return 0;
}

static int set_key(const cp_cli_t *cli, const char *flag, const char *key, const char *value)
{
    char err[320];
    if (cp_config_set(cli->table, cli->n_table, cli->cfg, key, value, err, sizeof err) == CP_OK)
        return 0;
    size_t k = strlen(key);   /* "key: reason" -> "--flag: reason" */
    return fail(cli, flag, !strncmp(err, key, k) && !strncmp(err + k, ": ", 2) ? err + k + 2 : err);
}

int cp_cli_parse(const cp_cli_t *cli, int argc, char **argv)
{
    int help = 0, print = 0, rc;
    if ((rc = load_files(cli, argc, argv, &help)) != 0)
        return rc;
    if (help) {
        cp_cli_usage(cli, stdout);
        return 0;
    }
    char err[320];
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const cp_cli_opt_t *o = own_option(cli, a);
        rc = 0;
        int takes_value = o ? o->arg != NULL
                            : (!strcmp(a, "--config") || !strcmp(a, "--set") || !strcmp(a, "--lcm-url"));
        if (!o && !takes_value && strcmp(a, "--print-config") != 0) {
            (void)fprintf(stderr, "%s: unknown option '%s' (see --help)\n", cli->prog, a);
            return 2;
        }
        const char *v = NULL;
        if (takes_value) {
            if (i + 1 >= argc)
                return fail(cli, a, "needs a value");
            v = argv[++i];
        }
        if (o) {
            if (o->key)
                rc = set_key(cli, a, o->key, v ? v : "true");
            else if (!cli->on_option)
                rc = fail(cli, a, "not handled");
            else if (cli->on_option(cli->ctx, a, v, err, sizeof err) != 0)
                rc = fail(cli, a, err);
        } else if (!strcmp(a, "--config")) {
            /* loaded in pass 1 */
        } else if (!strcmp(a, "--set")) {
            if (cp_config_set_pair(cli->table, cli->n_table, cli->cfg, v, err, sizeof err) != CP_OK)
                rc = fail(cli, "--set", err);
        } else if (!strcmp(a, "--lcm-url")) {
            if (table_has(cli, "lcm_url"))
                rc = set_key(cli, a, "lcm_url", v);
            else if (!cli->lcm_url)
                rc = fail(cli, a, "this program takes no LCM URL");
            else if (strlen(v) >= cli->lcm_url_size)
                rc = fail(cli, a, "URL too long");
            else
                (void)snprintf(cli->lcm_url, cli->lcm_url_size, "%s", v);
        } else {
            print = 1;                                     /* --print-config */
        }
        if (rc != 0)
            return rc;
    }
    if (cli->check && cli->check(cli->ctx, err, sizeof err) != 0)
        return fail(cli, NULL, err);
    if (print) {
        cp_config_print(cli->table, cli->n_table, cli->cfg, stdout);
        if (cli->print_more)
            cli->print_more(cli->ctx, stdout);
        return 0;
    }
    return CP_CLI_RUN;
}
