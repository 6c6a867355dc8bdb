/* The detector object: preprocess -> forward -> postprocess (after OpenCV
 * samples/dnn/object_detection.cpp), one model family chosen when the model
 * is loaded, no globals. detect() runs several frames and all their tiles in
 * batches of up to batch_max network inputs, then decodes (yolo_decode.h,
 * ssd_decode.h) and runs one NMS per frame (nms.h). Every buffer is sized at
 * load, so detecting does not grow memory. */
#ifndef CP_DETECT_MODEL_H
#define CP_DETECT_MODEL_H

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "box.h"
#include "classes.h"
#include "letterbox.h"
#include "tiling.h"

namespace cpd {

enum class Family {
    DarknetYolo,   /* .cfg + .weights, readNetFromDarknet, letterbox, RGB/255 */
    Yolov8Onnx,    /* .onnx [1,4+nc,N], readNetFromONNX, letterbox pad 114, RGB/255 */
    SsdTf          /* .pb + .pbtxt, readNetFromTensorflow, plain resize, RGB 0..255 */
};

const char *family_name(Family f);

/* What to load: resolved from a name or a path (model_resolve.h). */
struct ModelSpec {
    Family family = Family::DarknetYolo;
    std::string name;          /* short name for logs */
    std::string file_a;        /* .cfg / .onnx / .pb */
    std::string file_b;        /* .weights / (none) / .pbtxt */
    int input = 416;           /* network input side (px) */
    ClassSet persons;          /* model classes that are persons */
};

constexpr int kMaxBatchFrames = 4;   /* frames one detect() call takes */

struct DetectorParams {
    float score_thr = 0.25f;
    float nms_iou = 0.45f;
    int batch_max = 1;          /* network inputs per forward, 1..kMaxTiles */
    int threads = 2;            /* cv::setNumThreads */
    TileSpec tiles;
};

class Detector {
public:
    Detector();
    ~Detector();
    Detector(const Detector &) = delete;
    Detector &operator=(const Detector &) = delete;

    /* Loads and checks the model: reads the files, runs one forward on a
     * blank input and checks the output tensor shapes. Returns 0, or a
     * negative cp_err_t with a one-line reason in err. */
    int load(const ModelSpec &spec, const DetectorParams &params, std::string &err);

    /* Detects persons in frames[0..n) (BGR, 8-bit, 1 <= n <= kMaxBatchFrames).
     * out[i] gets frame i's persons in frame pixels, best first; t[i] its share
     * of each stage's time. Returns 0, or a negative cp_err_t with err set
     * (bad frame, forward failure, wrong-size output tensor). */
    int detect(const cv::Mat *frames, int n, Detections *out, StageTimes *t, std::string &err);

    bool loaded() const { return loaded_; }
    const ModelSpec &spec() const { return spec_; }
    const DetectorParams &params() const { return params_; }
    /* Network inputs run by the last detect() call (tiles x frames). */
    int last_inputs() const { return last_inputs_; }
    /* The loaded network, for callers that feed it inputs of their own
     * shape (band_detect.h). */
    cv::dnn::Net &net() { return net_; }

private:
    struct Job {
        int frame;
        cv::Rect tile;     /* in frame pixels */
        InputMap map;      /* set by preprocess */
    };
    int preprocess(const cv::Mat &tile, cv::Mat &dst, InputMap &map) const;
    int forward(int count, std::string &err);
    int decode(int job_base, int count, std::string &err);

    ModelSpec spec_;
    DetectorParams params_;
    bool loaded_ = false;
    int last_inputs_ = 0;
    cv::dnn::Net net_;
    std::vector<cv::String> out_names_;
    std::vector<cv::Mat> outs_;
    std::vector<cv::Mat> inputs_;     /* batch_max preprocessed inputs */
    std::vector<cv::Mat> batch_;      /* the inputs of one forward */
    cv::Mat blob_;
    std::vector<Job> jobs_;           /* capacity kMaxBatchFrames * kMaxTiles */
    std::unique_ptr<Candidates[]> cand_;   /* one per frame of a call */
};

} // namespace cpd

#endif
