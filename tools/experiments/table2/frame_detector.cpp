/* FrameDetector: the band or full-frame YOLOv3-tiny (frame_detector.h). */
#include "frame_detector.h"

#include <cstdio>
#include <memory>

#include "cp_err.h"
#include "cp_time.h"
#include "model_resolve.h"

namespace t2 {

int FrameDetector::load(const DetectorSetup &s, std::string &err)
{
    setup_ = s;
    cpd::ModelSpec spec;
    int rc = cpd::resolve_model("yolov3-tiny", "", 0, "", spec, err);
    if (rc < 0)
        return rc;
    cpd::DetectorParams p;
    p.score_thr = s.score;
    p.threads = s.threads;
    if (s.mode == DetectMode::Band) {
        cpd::BandSpec b;
        b.y0 = s.band_y0;
        b.y1 = s.band_y1;
        return band_.load(spec, p, b, 640, 480, err);
    }
    return full_.load(spec, p, err);
}

int FrameDetector::detect(const cv::Mat &bgr, cpd::Detections &out, std::string &err)
{
    out.clear();
    if (bgr.empty())
        return 0;
    const cp_mono_ns_t t0 = cp_mono_now();
    cpd::StageTimes t;
    const int rc = setup_.mode == DetectMode::Band ? band_.detect(bgr, out, &t, err)
                                                   : full_.detect(&bgr, 1, &out, &t, err);
    ms_ += static_cast<double>(cp_mono_now() - t0) / 1e6;
    ++frames_;
    return rc;
}

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE *)>;

struct Record {
    int32_t vehicle, tick, quality, n;
    uint64_t lost[CP_MAX_FRAGMENTS / 64];
};

struct BoxRecord {
    float x, y, w, h, score;
};

} // namespace

int DetectCache::save(const std::string &path, const std::string &tag) const
{
    const std::string tmp = path + ".tmp";
    File f(std::fopen(tmp.c_str(), "wb"), std::fclose);
    if (!f)
        return CP_ERR_IO;
    bool ok = std::fprintf(f.get(), "%s\n", tag.c_str()) > 0;
    const uint64_t count = map_.size();
    ok = ok && std::fwrite(&count, sizeof count, 1, f.get()) == 1;
    for (const auto &kv : map_) {
        Record r{kv.first.vehicle, kv.first.tick, kv.first.quality, static_cast<int32_t>(kv.second.n), {}};
        for (std::size_t i = 0; i < kv.first.lost.size(); ++i)
            r.lost[i] = kv.first.lost[i];
        ok = ok && std::fwrite(&r, sizeof r, 1, f.get()) == 1;
        for (std::size_t i = 0; i < kv.second.n && ok; ++i) {
            const cpd::Box &b = kv.second[i];
            const BoxRecord br{b.x, b.y, b.w, b.h, b.score};
            ok = std::fwrite(&br, sizeof br, 1, f.get()) == 1;
        }
    }
    if (std::fclose(f.release()) != 0 || !ok) {
        (void)std::remove(tmp.c_str());
        return CP_ERR_IO;
    }
    return std::rename(tmp.c_str(), path.c_str()) == 0 ? 0 : CP_ERR_IO;
}

int DetectCache::load(const std::string &path, const std::string &tag)
{
    File f(std::fopen(path.c_str(), "rb"), std::fclose);
    if (!f)
        return CP_ERR_IO;
    std::string line;
    for (int c; (c = std::fgetc(f.get())) != EOF && c != '\n';)
        line.push_back(static_cast<char>(c));
    uint64_t count = 0;
    if (line != tag || std::fread(&count, sizeof count, 1, f.get()) != 1 || count > 1000000)
        return CP_ERR_DECODE;
    std::map<FrameKey, cpd::Detections> m;
    for (uint64_t k = 0; k < count; ++k) {
        Record r;
        if (std::fread(&r, sizeof r, 1, f.get()) != 1 || r.n < 0 || r.n > static_cast<int32_t>(cpd::kMaxDetections))
            return CP_ERR_DECODE;
        FrameKey key;
        key.vehicle = r.vehicle;
        key.tick = r.tick;
        key.quality = r.quality;
        for (std::size_t i = 0; i < key.lost.size(); ++i)
            key.lost[i] = r.lost[i];
        cpd::Detections d;
        for (int32_t i = 0; i < r.n; ++i) {
            BoxRecord br;
            if (std::fread(&br, sizeof br, 1, f.get()) != 1)
                return CP_ERR_DECODE;
            cpd::Box b;
            b.x = br.x;
            b.y = br.y;
            b.w = br.w;
            b.h = br.h;
            b.score = br.score;
            (void)d.push(b);
        }
        m[key] = d;
    }
    map_.swap(m);
    return 0;
}

} // namespace t2
