/* The experiment's detector: YOLOv3-tiny (the project's default model,
 * detector/) on the horizon band of each frame (detector/band_detect.h),
 * or on the full frame, with a cache so that each distinct frame (camera,
 * tick, quality, lost stripes) is detected once. */
#ifndef T2_FRAME_DETECTOR_H
#define T2_FRAME_DETECTOR_H

#include <cstdint>
#include <map>
#include <string>
#include <tuple>

#include <opencv2/core.hpp>

#include "band_detect.h"
#include "channel.h"
#include "model.h"

namespace t2 {

enum class DetectMode { Band = 0, Full = 1 };

struct DetectorSetup {
    DetectMode mode = DetectMode::Band;
    float band_y0 = 0.25f, band_y1 = 1.0f;    /* rows 120-479 of 480 */
    float score = 0.25f;                       /* the project's default threshold */
    int threads = 1;                           /* cv::setNumThreads (global) */
};

class FrameDetector {
public:
    int load(const DetectorSetup &s, std::string &err);
    /* Detects one BGR frame (640 x 480); an empty frame has no detections. */
    int detect(const cv::Mat &bgr, cpd::Detections &out, std::string &err);
    double ms_total() const { return ms_; }
    long long frames() const { return frames_; }

private:
    DetectorSetup setup_;
    cpd::BandDetector band_;
    cpd::Detector full_;
    double ms_ = 0;
    long long frames_ = 0;
};

/* What identifies a frame's bytes at the ego: the camera, the tick, the
 * quality it was coded at (0 = the camera's own JPEG) and the lost stripes. */
struct FrameKey {
    int vehicle = 0, tick = 0, quality = 0;
    LostMask lost{};
    bool operator<(const FrameKey &o) const
    {
        return std::tie(vehicle, tick, quality, lost) < std::tie(o.vehicle, o.tick, o.quality, o.lost);
    }
};

class DetectCache {
public:
    void clear() { map_.clear(); }
    /* The cache on disk, so a rerun of the same episodes (another method
     * added) detects only frames it has not seen. tag names what the
     * detections depend on (run seed, episode, detector setup); a file with
     * another tag, or damaged, is ignored. Both return 0 or a negative cp_err_t. */
    int save(const std::string &path, const std::string &tag) const;
    int load(const std::string &path, const std::string &tag);
    const cpd::Detections *find(const FrameKey &k) const
    {
        auto it = map_.find(k);
        return it == map_.end() ? nullptr : &it->second;
    }
    const cpd::Detections &put(const FrameKey &k, const cpd::Detections &d) { return map_[k] = d; }
    std::size_t size() const { return map_.size(); }
    long long hits = 0, misses = 0;

private:
    std::map<FrameKey, cpd::Detections> map_;
};

} // namespace t2

#endif
