/* Band-crop detection (band_detect.h): crop, letterbox to net_w x h32,
 * forward on the network Detector::load checked, decode, and one NMS with
 * the optional full-frame pass's boxes. */
#include "band_detect.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "cp_err.h"
#include "cp_time.h"
#include "nms.h"
#include "yolo_decode.h"

namespace cpd {

int band_net_height(int band_w, int band_h, int net_w)
{
    if (band_w <= 0 || band_h <= 0 || net_w <= 0)
        return 0;
    const double h = std::ceil(static_cast<double>(band_h) * net_w / band_w);
    return (static_cast<int>(h) + 31) / 32 * 32;
}

int BandDetector::load(const ModelSpec &spec, const DetectorParams &params, const BandSpec &band, int frame_w,
                       int frame_h, std::string &err)
{
    if (spec.family != Family::DarknetYolo) {
        err = "band detection needs a Darknet YOLO model (any input height), not " +
              std::string(family_name(spec.family));
        return CP_ERR_ARG;
    }
    if (!(band.y0 >= 0.0f && band.y1 <= 1.0f && band.y1 > band.y0) || frame_w < 32 || frame_h < 32) {
        err = "band rows or frame size out of range";
        return CP_ERR_ARG;
    }
    const int rc = full_.load(spec, params, err);
    if (rc < 0)
        return rc;
    band_ = band;
    const int y0 = static_cast<int>(std::lround(band.y0 * static_cast<float>(frame_h)));
    const int y1 = static_cast<int>(std::lround(band.y1 * static_cast<float>(frame_h)));
    rect_ = cv::Rect(0, y0, frame_w, std::max(1, y1 - y0));
    frame_h_ = frame_h;
    const int nw = band.net_w > 0 ? band.net_w : spec.input;
    if (nw % 32) {
        err = "band net width " + std::to_string(nw) + " is not a multiple of 32";
        return CP_ERR_ARG;
    }
    net_ = cv::Size(nw, band_net_height(rect_.width, rect_.height, nw));
    input_.create(net_, CV_8UC3);
    out_names_ = full_.net().getUnconnectedOutLayersNames();
    return 0;
}

void BandDetector::set_band_top(int y0)
{
    rect_.y = std::clamp(y0, 0, std::max(0, frame_h_ - rect_.height));
}

int BandDetector::detect(const cv::Mat &frame, Detections &out, StageTimes *t, std::string &err)
{
    if (!full_.loaded()) {
        err = "no model loaded";
        return CP_ERR_STATE;
    }
    if (frame.type() != CV_8UC3 || frame.cols != rect_.width || frame.rows < rect_.y + rect_.height) {
        err = "band detect: frame is not 8-bit BGR of the size given at load";
        return CP_ERR_ARG;
    }
    StageTimes st;
    cp_mono_ns_t t0 = cp_mono_now();
    /* Letterbox the band: same scale both ways, centred, pad 114 as YOLO. */
    const float s = std::min(static_cast<float>(net_.width) / static_cast<float>(rect_.width),
                             static_cast<float>(net_.height) / static_cast<float>(rect_.height));
    const int nw = std::clamp(static_cast<int>(std::lround(static_cast<float>(rect_.width) * s)), 1, net_.width);
    const int nh = std::clamp(static_cast<int>(std::lround(static_cast<float>(rect_.height) * s)), 1, net_.height);
    InputMap m;
    m.pad_x = static_cast<float>((net_.width - nw) / 2);
    m.pad_y = static_cast<float>((net_.height - nh) / 2);
    m.sx = static_cast<float>(nw) / static_cast<float>(rect_.width);
    m.sy = static_cast<float>(nh) / static_cast<float>(rect_.height);
    m.off_x = static_cast<float>(rect_.x);
    m.off_y = static_cast<float>(rect_.y);
    m.clip_w = static_cast<float>(frame.cols);
    m.clip_h = static_cast<float>(frame.rows);
    input_.setTo(cv::Scalar(114, 114, 114));
    cv::Mat roi = input_(cv::Rect(static_cast<int>(m.pad_x), static_cast<int>(m.pad_y), nw, nh));
    cv::resize(frame(rect_), roi, roi.size(), 0, 0, cv::INTER_LINEAR);
    try {
        cv::dnn::blobFromImage(input_, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), true, false, CV_32F);
    } catch (const cv::Exception &e) {
        err = "band preprocess failed: " + e.msg;
        return CP_ERR_STATE;
    }
    st.pre_ms = static_cast<double>(cp_mono_now() - t0) / static_cast<double>(CP_NS_PER_MS);
    t0 = cp_mono_now();
    try {
        full_.net().setInput(blob_);
        full_.net().forward(outs_, out_names_);
    } catch (const cv::Exception &e) {
        err = "band forward failed: " + e.msg;
        return CP_ERR_STATE;
    }
    st.forward_ms = static_cast<double>(cp_mono_now() - t0) / static_cast<double>(CP_NS_PER_MS);
    t0 = cp_mono_now();
    cand_.clear();
    for (const cv::Mat &o : outs_)
        if (decode_darknet(o, 0, net_.width, net_.height, m, full_.params().score_thr, full_.spec().persons,
                           cand_) < 0) {
            err = "band output tensor of unexpected shape";
            return CP_ERR_RANGE;
        }
    st.post_ms = static_cast<double>(cp_mono_now() - t0) / static_cast<double>(CP_NS_PER_MS);
    if (band_.full_pass) {
        StageTimes ft;
        const int rc = full_.detect(&frame, 1, &full_dets_, &ft, err);
        if (rc < 0)
            return rc;
        for (std::size_t i = 0; i < full_dets_.n; ++i)
            (void)cand_.push(full_dets_[i]);
        st.pre_ms += ft.pre_ms;
        st.forward_ms += ft.forward_ms;
        st.post_ms += ft.post_ms;
    }
    t0 = cp_mono_now();
    nms(cand_, full_.params().nms_iou, out);
    st.post_ms += static_cast<double>(cp_mono_now() - t0) / static_cast<double>(CP_NS_PER_MS);
    if (t)
        *t = st;
    return 0;
}

} // namespace cpd
