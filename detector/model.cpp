/* Detector: load-time family choice, batched preprocess/forward/decode,
 * per-frame NMS, per-stage timing (CLOCK_MONOTONIC through cp_mono_now). */
#include "model.h"

#include <algorithm>
#include <cstdio>
#include <sys/stat.h>

#include <opencv2/imgproc.hpp>

#include "cp_err.h"
#include "cp_time.h"
#include "nms.h"
#include "ssd_decode.h"
#include "yolo_decode.h"

namespace cpd {

namespace {

/* OpenCV's messages end in newlines; errors here are one line. */
std::string one_line(const std::string &msg)
{
    std::string s = msg;
    for (char &c : s)
        if (c == '\n' || c == '\r')
            c = ' ';
    while (!s.empty() && s.back() == ' ')
        s.pop_back();
    return s;
}

double ms_since(cp_mono_ns_t t0)
{
    return static_cast<double>(cp_mono_now() - t0) / static_cast<double>(CP_NS_PER_MS);
}

/* OpenCV's Darknet importer reads a truncated .weights file without a word
 * and leaves the rest of the network uninitialised. The file is a 20-byte
 * header and then every parameter as float32, so its size must match the
 * loaded network's parameter count; OpenCV also holds a few non-file blobs
 * (the YOLO anchors), hence the small slack. */
int check_darknet_size(cv::dnn::Net &net, const std::string &weights, std::string &err)
{
    struct stat st;
    if (::stat(weights.c_str(), &st) != 0) {
        err = "cannot stat " + weights;
        return CP_ERR_IO;
    }
    std::size_t params = 0;
    for (const cv::String &name : net.getLayerNames())
        for (const cv::Mat &b : net.getLayer(net.getLayerId(name))->blobs)
            params += b.total();
    const long long expect = 20 + 4 * static_cast<long long>(params);
    const long long got = static_cast<long long>(st.st_size);
    if (got + 4096 < expect || got > expect + 4096) {
        err = weights + ": " + std::to_string(got) + " bytes, the cfg needs about " + std::to_string(expect) +
              " (truncated or for another cfg)";
        return CP_ERR_IO;
    }
    return 0;
}

} // namespace

const char *family_name(Family f)
{
    switch (f) {
    case Family::DarknetYolo: return "darknet-yolo";
    case Family::Yolov8Onnx: return "yolov8-onnx";
    case Family::SsdTf: return "ssd-tf";
    }
    return "?";
}

Detector::Detector() = default;
Detector::~Detector() = default;

int Detector::load(const ModelSpec &spec, const DetectorParams &params, std::string &err)
{
    loaded_ = false;
    if (spec.input < 32 || spec.input > 2048 || (spec.family != Family::SsdTf && spec.input % 32)) {
        err = "model input size " + std::to_string(spec.input) + " invalid (32..2048, YOLO: a multiple of 32)";
        return CP_ERR_ARG;
    }
    if (params.batch_max < 1 || params.batch_max > kMaxTiles * kMaxBatchFrames) {
        err = "batch_max " + std::to_string(params.batch_max) + " out of range";
        return CP_ERR_ARG;
    }
    cv::Rect probe[kMaxTiles];
    if (make_tiles(640, 480, params.tiles, probe) < 0) {
        err = "tile settings invalid (grid, overlap or ROI out of range)";
        return CP_ERR_ARG;
    }
    spec_ = spec;
    params_ = params;
    cv::setNumThreads(std::clamp(params.threads, 1, 2));
    try {
        switch (spec.family) {
        case Family::DarknetYolo: net_ = cv::dnn::readNetFromDarknet(spec.file_a, spec.file_b); break;
        case Family::Yolov8Onnx: net_ = cv::dnn::readNetFromONNX(spec.file_a); break;
        case Family::SsdTf: net_ = cv::dnn::readNetFromTensorflow(spec.file_a, spec.file_b); break;
        }
    } catch (const cv::Exception &e) {
        err = "cannot load " + spec.name + " (" + family_name(spec.family) + ") from " + spec.file_a +
              ": " + one_line(e.msg);
        return CP_ERR_IO;
    }
    if (net_.empty()) {
        err = "cannot load " + spec.name + " from " + spec.file_a + ": empty network";
        return CP_ERR_IO;
    }
    if (spec.family == Family::DarknetYolo) {
        const int rc = check_darknet_size(net_, spec.file_b, err);
        if (rc < 0)
            return rc;
    }
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    out_names_ = net_.getUnconnectedOutLayersNames();
    inputs_.assign(static_cast<std::size_t>(params.batch_max), cv::Mat());
    for (auto &m : inputs_)
        m.create(spec.input, spec.input, CV_8UC3);
    jobs_.clear();
    jobs_.reserve(static_cast<std::size_t>(kMaxBatchFrames * kMaxTiles));
    batch_.reserve(static_cast<std::size_t>(params.batch_max));
    cand_.reset(new Candidates[kMaxBatchFrames]);
    loaded_ = true;

    /* Check the output tensors once on a blank frame, so a wrong model fails
     * here with a clear reason rather than on the first real frame. */
    cv::Mat blank(spec.input, spec.input, CV_8UC3, cv::Scalar(114, 114, 114));
    Detections d;
    StageTimes t;
    DetectorParams saved = params_;
    params_.tiles = TileSpec();
    const int rc = detect(&blank, 1, &d, &t, err);
    params_ = saved;
    if (rc < 0) {
        loaded_ = false;
        err = "model " + spec.name + " failed its check at input " + std::to_string(spec.input) + ": " + err;
        return rc;
    }
    return 0;
}

int Detector::preprocess(const cv::Mat &tile, cv::Mat &dst, InputMap &map) const
{
    switch (spec_.family) {
    case Family::DarknetYolo:
    case Family::Yolov8Onnx: map = letterbox(tile, spec_.input, cv::Scalar(114, 114, 114), dst); break;
    case Family::SsdTf: map = stretch(tile, spec_.input, dst); break;
    }
    return 0;
}

int Detector::forward(int count, std::string &err)
{
    const bool yolo = spec_.family != Family::SsdTf;
    try {
        batch_.assign(inputs_.begin(), inputs_.begin() + count);   /* headers only; capacity kept */
        cv::dnn::blobFromImages(batch_, blob_, yolo ? 1.0 / 255.0 : 1.0, cv::Size(), cv::Scalar(), true,
                                false, CV_32F);
        net_.setInput(blob_);
        net_.forward(outs_, out_names_);
    } catch (const cv::Exception &e) {
        err = "forward failed: " + one_line(e.msg);
        return CP_ERR_STATE;
    }
    return 0;
}

int Detector::decode(int job_base, int count, std::string &err)
{
    for (int b = 0; b < count; ++b) {
        const Job &job = jobs_[static_cast<std::size_t>(job_base + b)];
        Candidates &cand = cand_[job.frame];
        int rc = 0;
        switch (spec_.family) {
        case Family::DarknetYolo:
            if (outs_.empty())
                rc = CP_ERR_RANGE;
            for (const cv::Mat &o : outs_) {
                /* A batch of one comes back 2-D from OpenCV's importer. */
                rc = decode_darknet(o, b, spec_.input, spec_.input, job.map,
                                    params_.score_thr, spec_.persons, cand);
                if (rc < 0)
                    break;
            }
            break;
        case Family::Yolov8Onnx:
            rc = outs_.size() == 1 ? decode_yolov8(outs_[0], b, job.map, params_.score_thr, spec_.persons, cand)
                                   : CP_ERR_RANGE;
            break;
        case Family::SsdTf:
            rc = outs_.size() == 1 ? decode_ssd(outs_[0], b, spec_.input, job.map, params_.score_thr,
                                                spec_.persons, cand)
                                   : CP_ERR_RANGE;
            break;
        }
        if (rc < 0) {
            char shape[96] = "";
            int off = 0;
            for (std::size_t i = 0; i < outs_.size() && off < 80; ++i) {
                off += std::snprintf(shape + off, sizeof shape - static_cast<std::size_t>(off), "%s[", i ? " " : "");
                for (int d = 0; d < outs_[i].dims && off < 80; ++d)
                    off += std::snprintf(shape + off, sizeof shape - static_cast<std::size_t>(off), "%s%d",
                                         d ? "x" : "", outs_[i].size[d]);
                off += std::snprintf(shape + off, sizeof shape - static_cast<std::size_t>(off), "]");
            }
            err = std::string("output tensor of unexpected shape for ") + family_name(spec_.family) + ": " + shape;
            return CP_ERR_RANGE;
        }
    }
    return 0;
}

int Detector::detect(const cv::Mat *frames, int n, Detections *out, StageTimes *t, std::string &err)
{
    if (!loaded_) {
        err = "no model loaded";
        return CP_ERR_STATE;
    }
    if (n < 1 || n > kMaxBatchFrames) {
        err = "detect: frame count out of range";
        return CP_ERR_ARG;
    }
    jobs_.clear();
    for (int i = 0; i < n; ++i) {
        const cv::Mat &f = frames[i];
        if (f.empty() || f.type() != CV_8UC3 || f.cols < 8 || f.rows < 8) {
            err = "detect: frame " + std::to_string(i) + " is empty or not 8-bit BGR";
            return CP_ERR_ARG;
        }
        cand_[i].clear();
        t[i] = StageTimes();
    }
    double pre = 0, fwd = 0, post = 0;
    cp_mono_ns_t t0 = cp_mono_now();
    /* Tiles of every frame become jobs; one job per network input. */
    for (int i = 0; i < n; ++i) {
        cv::Rect tiles[kMaxTiles];
        const int nt = make_tiles(frames[i].cols, frames[i].rows, params_.tiles, tiles);
        if (nt < 0) {
            err = "detect: tile settings do not fit a " + std::to_string(frames[i].cols) + "x" +
                  std::to_string(frames[i].rows) + " frame";
            return CP_ERR_ARG;
        }
        for (int k = 0; k < nt; ++k) {
            Job j;
            j.frame = i;
            j.tile = tiles[k];
            jobs_.push_back(j);
        }
    }
    last_inputs_ = static_cast<int>(jobs_.size());
    pre += ms_since(t0);
    const int total = static_cast<int>(jobs_.size());
    for (int base = 0; base < total; base += params_.batch_max) {
        const int count = std::min(params_.batch_max, total - base);
        t0 = cp_mono_now();
        for (int b = 0; b < count; ++b) {
            Job &j = jobs_[static_cast<std::size_t>(base + b)];
            const cv::Rect &r = j.tile;
            InputMap m;
            (void)preprocess(frames[j.frame](r), inputs_[static_cast<std::size_t>(b)], m);
            m.off_x = static_cast<float>(r.x);
            m.off_y = static_cast<float>(r.y);
            m.clip_w = static_cast<float>(frames[j.frame].cols);
            m.clip_h = static_cast<float>(frames[j.frame].rows);
            j.map = m;
        }
        pre += ms_since(t0);
        t0 = cp_mono_now();
        int rc = forward(count, err);
        fwd += ms_since(t0);
        if (rc < 0)
            return rc;
        t0 = cp_mono_now();
        rc = decode(base, count, err);
        post += ms_since(t0);
        if (rc < 0)
            return rc;
    }
    t0 = cp_mono_now();
    for (int i = 0; i < n; ++i)
        nms(cand_[i], params_.nms_iou, out[i]);
    post += ms_since(t0);
    for (int i = 0; i < n; ++i) {
        t[i].pre_ms = pre / n;
        t[i].forward_ms = fwd / n;
        t[i].post_ms = post / n;
    }
    return 0;
}

} // namespace cpd
