/* Band-crop detection: the network runs on a horizontal band of the frame
 * (the rows around the horizon where pedestrians of a forward road camera
 * stand), letterboxed to a non-square input of the same width as the
 * full-frame input, so a pedestrian has the same size in network pixels as
 * in a full-frame pass while the input has fewer rows to compute. Rows
 * 120-479 of a 640x480 frame go to 416x256 (scale 0.65, as the full frame
 * at 416). Optionally a full-frame pass as well, for people too close to fit
 * the band; both go through one NMS. Darknet YOLO models only (their
 * OpenCV importer takes any input size that is a multiple of 32). Buffers
 * are sized at load, so detecting does not grow memory. */
#ifndef CP_DETECT_BAND_DETECT_H
#define CP_DETECT_BAND_DETECT_H

#include <string>

#include <opencv2/core.hpp>

#include "box.h"
#include "model.h"

namespace cpd {

struct BandSpec {
    float y0 = 0.25f, y1 = 1.0f;   /* band rows as fractions of the frame height */
    int net_w = 0;                 /* network input width; 0 = the model's input */
    bool full_pass = false;        /* also run the whole frame at the model's input */
};

/* Network input height for a band of band_h x band_w frame pixels at
 * width net_w: the scaled height rounded up to a multiple of 32. */
int band_net_height(int band_w, int band_h, int net_w);

class BandDetector {
public:
    /* Loads the model (Detector::load, with its checks) and sizes the band
     * input for frames of frame_w x frame_h. Returns 0, or a negative
     * cp_err_t with a one-line reason (not a Darknet model, empty band). */
    int load(const ModelSpec &spec, const DetectorParams &params, const BandSpec &band, int frame_w,
             int frame_h, std::string &err);
    /* Detects persons in one BGR frame of the size given at load. out gets
     * them in frame pixels, best first. Returns 0 or a negative cp_err_t. */
    int detect(const cv::Mat &frame, Detections &out, StageTimes *t, std::string &err);

    /* Moves the band to start at frame row y0 (clamped so it stays inside
     * the frame); its height and the network input stay as loaded, so a
     * band placed per camera costs no network reshape. */
    void set_band_top(int y0);

    const BandSpec &band() const { return band_; }
    cv::Rect band_rect() const { return rect_; }
    cv::Size net_size() const { return net_; }

private:
    Detector full_;
    BandSpec band_;
    cv::Rect rect_;
    int frame_h_ = 0;
    cv::Size net_;
    cv::Mat input_, blob_;
    std::vector<cv::Mat> outs_;
    std::vector<cv::String> out_names_;
    Candidates cand_;
    Detections full_dets_;
};

} // namespace cpd

#endif
