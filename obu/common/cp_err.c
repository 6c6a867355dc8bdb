#include "cp_err.h"

const char *cp_strerror(int err)
{
    switch (err) {
    case CP_OK: return "ok";
    case CP_ERR_ARG: return "bad argument";
    case CP_ERR_RANGE: return "value out of range";
    case CP_ERR_FULL: return "capacity exhausted";
    case CP_ERR_DECODE: return "malformed message";
    case CP_ERR_IO: return "i/o error";
    case CP_ERR_PARSE: return "parse error";
    case CP_ERR_UNKNOWN: return "unknown";
    case CP_ERR_TIMEOUT: return "timeout";
    case CP_ERR_STATE: return "invalid state";
    default: return "unrecognised error code";
    }
}
