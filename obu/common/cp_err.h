/* One negative error-code enum for the C libraries (Cyclone's dds_return_t
 * habit): 0 is success, every failure a distinct negative value. */
#ifndef CP_ERR_H
#define CP_ERR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    CP_OK = 0,
    CP_ERR_ARG = -1,        /* bad argument from the caller           */
    CP_ERR_RANGE = -2,      /* value outside its allowed range        */
    CP_ERR_FULL = -3,       /* a fixed capacity is exhausted          */
    CP_ERR_DECODE = -4,     /* malformed or truncated message         */
    CP_ERR_IO = -5,         /* file or socket error                   */
    CP_ERR_PARSE = -6,      /* malformed config or input file         */
    CP_ERR_UNKNOWN = -7,    /* unknown key, sender or type            */
    CP_ERR_TIMEOUT = -8,    /* a deadline passed                      */
    CP_ERR_STATE = -9       /* call not valid in the current state    */
} cp_err_t;

/* Static text for a code, never NULL. */
const char *cp_strerror(int err);

#ifdef __cplusplus
}
#endif

#endif /* CP_ERR_H */
