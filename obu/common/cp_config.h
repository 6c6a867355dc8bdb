/* Configuration from a table (Redis config.c habit): each entry has a name,
 * type, range, default and help. A daemon declares its table once, over the
 * fields of its own config struct; files ("key = value" lines, '#' comments)
 * and "--set key=value" arguments are applied through it, and --help prints
 * it. Every rejected line names the key and why. */
#ifndef CP_CONFIG_H
#define CP_CONFIG_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { CP_CFG_INT, CP_CFG_DOUBLE, CP_CFG_BOOL, CP_CFG_STRING } cp_cfg_type_t;

#define CP_CFG_STRING_MAX 128

typedef struct {
    const char *name;
    cp_cfg_type_t type;
    size_t offset;          /* offsetof the field in the config struct */
    double min, max;        /* range for INT and DOUBLE */
    const char *def;        /* default, as text */
    const char *help;
} cp_cfg_entry_t;

/* Applies every default. Returns 0, or a negative cp_err_t if a default is
 * itself invalid (a programming error, reported). */
int cp_config_defaults(const cp_cfg_entry_t *table, size_t n, void *cfg);

/* Sets one key from text. On error writes a one-line reason to err. */
int cp_config_set(const cp_cfg_entry_t *table, size_t n, void *cfg, const char *key,
                  const char *value, char *err, size_t errlen);

/* Applies "key=value". */
int cp_config_set_pair(const cp_cfg_entry_t *table, size_t n, void *cfg, const char *pair,
                       char *err, size_t errlen);

/* Reads a file of "key = value" lines. err gets "FILE:LINE: reason". */
int cp_config_load(const cp_cfg_entry_t *table, size_t n, void *cfg, const char *path,
                   char *err, size_t errlen);

/* Strips leading and trailing white space in place; returns the start. */
char *cp_config_trim(char *s);

/* Prints the table: name, type, range, default, help. */
void cp_config_print_help(const cp_cfg_entry_t *table, size_t n, FILE *out);

/* Prints the effective values, one "key = value" per line. */
void cp_config_print(const cp_cfg_entry_t *table, size_t n, const void *cfg, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* CP_CONFIG_H */
