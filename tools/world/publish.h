/* LCM publication of cp-world's three message kinds, encoded into one
 * preallocated buffer and sent with CP_PUBLISH (the generated _publish
 * mallocs per call). Live and replay mode share it, so both put the same
 * bytes on the bus for the same records. */
#ifndef CPW_PUBLISH_H
#define CPW_PUBLISH_H

#include "simulation.h"

#include <lcm/lcm.h>

#include <cstdint>
#include <vector>

namespace cpw {

struct PublishCounters {
    uint64_t states = 0, frames = 0, truths = 0, errors = 0, oversize = 0;
};

class Publisher {
public:
    explicit Publisher(lcm_t *lc);
    /* utime: wall-clock stamp for the messages (us). Return 0 or a negative
     * cp_err_t; failures are also counted. */
    int state(const StateRecord &s, int64_t utime);
    int frame(const FrameRecord &f, const unsigned char *jpeg, size_t jpeg_size, int64_t utime,
              int64_t capture_utime);
    int truth(const FrameRecord &f, int64_t utime);
    const PublishCounters &counters() const { return n_; }

private:
    lcm_t *lc_;
    std::vector<uint8_t> buf_;
    PublishCounters n_;
};

} // namespace cpw

#endif
