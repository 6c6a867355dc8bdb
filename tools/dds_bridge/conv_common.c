/* Shared pieces of the per-type converters (convert.h). */
#include "convert.h"
#include "cp_err.h"

int cpb_check_count(long n, long cap)
{
    return (n < 0 || n > cap) ? CP_ERR_RANGE : CP_OK;
}
