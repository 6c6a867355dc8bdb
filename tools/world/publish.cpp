/* Message building for VEH_STATE_<id>, CAM_<id> and GT_<id> (lcmtypes/). */
#include "publish.h"

#include "vehicle_camera.h"

#include "cp_channels.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_limits.h"
#include "cp_camera_frame_t.h"
#include "cp_ground_truth_t.h"
#include "cp_vehicle_state_t.h"

namespace cpw {

/* Headroom for everything in camera_frame_t but the JPEG. */
constexpr size_t kFrameHeaderBytes = 4096;

Publisher::Publisher(lcm_t *lc) : lc_(lc), buf_(CP_MAX_JPEG_BYTES + kFrameHeaderBytes) {}

int Publisher::state(const StateRecord &s, int64_t utime)
{
    cp_vehicle_state_t m{};
    m.utime = utime;
    m.seq = s.tick;
    m.vehicle_id = s.vehicle_id;
    m.role = (int8_t)s.role;
    m.sim_time_s = s.sim_time_s;
    m.x = s.x;
    m.y = s.y;
    m.heading_rad = s.heading_rad;
    m.speed_mps = s.speed_mps;
    m.lane = s.lane;
    m.length_m = s.length_m;
    m.width_m = s.width_m;
    char ch[CP_CHANNEL_MAX];
    int rc = CP_PUBLISH(lc_, cp_channel(ch, CP_CH_VEH_STATE, s.vehicle_id), cp_vehicle_state_t, &m, buf_.data(),
                        buf_.size());
    rc < 0 ? ++n_.errors : ++n_.states;
    return rc;
}

int Publisher::frame(const FrameRecord &f, const unsigned char *jpeg, size_t jpeg_size, int64_t utime,
                     int64_t capture_utime)
{
    if (jpeg_size > CP_MAX_JPEG_BYTES) {
        ++n_.oversize;
        return CP_ERR_RANGE;
    }
    cp_camera_frame_t m{};
    m.utime = utime;
    m.seq = f.frame_id;
    m.vehicle_id = f.vehicle_id;
    m.frame_id = f.frame_id;
    m.capture_utime = capture_utime;
    m.sim_time_s = f.sim_time_s;
    m.speed_mps = f.speed_mps;
    cpd::camera_to_msg(f.cam, m.camera);
    m.jpeg_size = (int32_t)jpeg_size;
    m.jpeg = const_cast<uint8_t *>(jpeg); /* encode only reads it */
    char ch[CP_CHANNEL_MAX];
    int rc = CP_PUBLISH(lc_, cp_channel(ch, CP_CH_CAM, f.vehicle_id), cp_camera_frame_t, &m, buf_.data(),
                        buf_.size());
    rc < 0 ? ++n_.errors : ++n_.frames;
    return rc;
}

int Publisher::truth(const FrameRecord &f, int64_t utime)
{
    cp_ground_truth_t m{};
    m.utime = utime;
    m.seq = f.frame_id;
    m.vehicle_id = f.vehicle_id;
    m.frame_id = f.frame_id;
    m.sim_time_s = f.sim_time_s;
    m.visibility_m = f.visibility_m;
    fill_ground_truth(f.gt, &m);
    char ch[CP_CHANNEL_MAX];
    int rc = CP_PUBLISH(lc_, cp_channel(ch, CP_CH_GT, f.vehicle_id), cp_ground_truth_t, &m, buf_.data(),
                        buf_.size());
    rc < 0 ? ++n_.errors : ++n_.truths;
    return rc;
}

} // namespace cpw
