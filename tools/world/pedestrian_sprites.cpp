/* Pedestrian silhouettes from real footage. The camera of
 * vtest.avi (Debian opencv-doc) is fixed, so the per-pixel median of frames
 * spread over the clip is the empty plaza; a person is a connected blob of
 * pixels that differ from it. Only blobs shaped like one upright walker are
 * kept; the mask becomes the sprite's alpha, feathered by one pixel so pasted
 * people do not get jagged outlines. */
#include "sprites.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cpw {

namespace fs = std::filesystem;

Sprite make_sprite(const cv::Mat &rgba)
{
    if (rgba.type() != CV_8UC4 || rgba.empty())
        throw std::runtime_error("sprite must be a non-empty 8-bit RGBA image");
    Sprite s;
    s.rgba = rgba.clone();
    cv::Mat a;
    cv::extractChannel(rgba, a, 3);
    s.mask_pixels = cv::sum(a)[0] / 255.0;
    return s;
}

static cv::Mat median_background(cv::VideoCapture &cap, int nframes, int samples)
{
    std::vector<cv::Mat> frames;
    int step = std::max(1, nframes / samples);
    for (int i = 0; i < nframes && (int)frames.size() < samples; i += step) {
        cap.set(cv::CAP_PROP_POS_FRAMES, i);
        cv::Mat f;
        if (!cap.read(f) || f.empty())
            break;
        frames.push_back(f);
    }
    if (frames.size() < 5)
        throw std::runtime_error("video has too few readable frames for a background");
    cv::Mat bg(frames[0].size(), CV_8UC3);
    std::vector<uchar> v(frames.size());
    const size_t mid = frames.size() / 2;
    for (int y = 0; y < bg.rows; ++y)
        for (int x = 0; x < bg.cols; ++x)
            for (int c = 0; c < 3; ++c) {
                for (size_t k = 0; k < frames.size(); ++k)
                    v[k] = frames[k].at<cv::Vec3b>(y, x)[c];
                std::nth_element(v.begin(), v.begin() + (long)mid, v.end());
                bg.at<cv::Vec3b>(y, x)[c] = v[mid];
            }
    return bg;
}

SpriteSet extract_sprites(const std::string &video_path, const ExtractParams &p)
{
    cv::VideoCapture cap(video_path);
    if (!cap.isOpened())
        throw std::runtime_error("cannot open video " + video_path);
    int nframes = (int)cap.get(cv::CAP_PROP_FRAME_COUNT);
    if (nframes <= 0)
        throw std::runtime_error("video " + video_path + " reports no frames");
    cv::Mat bg = median_background(cap, nframes, p.background_samples);

    SpriteSet set;
    set.source = video_path;
    cv::Mat kopen = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
    cv::Mat kclose = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 9));
    for (int i = 0; i < nframes && (int)set.sprites.size() < p.max_sprites; i += p.frame_step) {
        cap.set(cv::CAP_PROP_POS_FRAMES, i);
        cv::Mat f;
        if (!cap.read(f) || f.empty())
            break;
        cv::Mat diff, d1, mask;
        cv::absdiff(f, bg, diff);
        std::vector<cv::Mat> ch;
        cv::split(diff, ch);
        cv::max(ch[0], ch[1], d1);
        cv::max(d1, ch[2], d1);
        cv::threshold(d1, mask, p.diff_threshold, 255, cv::THRESH_BINARY);
        cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kopen);
        cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kclose);
        cv::Mat labels, stats, centroids;
        int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
        int taken = 0;
        for (int l = 1; l < n && taken < 2 && (int)set.sprites.size() < p.max_sprites; ++l) {
            int x = stats.at<int>(l, cv::CC_STAT_LEFT), y = stats.at<int>(l, cv::CC_STAT_TOP);
            int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
            int area = stats.at<int>(l, cv::CC_STAT_AREA);
            double aspect = (double)h / std::max(1, w);
            double fill = (double)area / std::max(1, w * h);
            if (h < p.min_height_px || h > p.max_height_px || aspect < p.min_aspect ||
                aspect > p.max_aspect || fill < p.min_fill)
                continue;
            if (x <= 2 || y <= 2 || x + w >= f.cols - 2 || y + h >= f.rows - 2)
                continue; /* cut by the frame: not a whole person */
            cv::Rect r(x, y, w, h);
            cv::Mat m = (labels(r) == l);
            cv::Mat alpha;
            cv::GaussianBlur(m, alpha, cv::Size(3, 3), 0.8);
            cv::Mat rgba;
            cv::cvtColor(f(r), rgba, cv::COLOR_BGR2BGRA);
            cv::insertChannel(alpha, rgba, 3);
            set.sprites.push_back(make_sprite(rgba));
            ++taken;
        }
    }
    if (set.sprites.empty())
        throw std::runtime_error("no pedestrian silhouettes found in " + video_path);
    return set;
}

void save_sprites(const SpriteSet &set, const std::string &dir)
{
    fs::create_directories(dir);
    for (size_t i = 0; i < set.sprites.size(); ++i) {
        char name[32];
        (void)std::snprintf(name, sizeof name, "ped_%03zu.png", i);
        if (!cv::imwrite((fs::path(dir) / name).string(), set.sprites[i].rgba))
            throw std::runtime_error(std::string("cannot write sprite ") + name + " in " + dir);
    }
    std::ofstream mf(fs::path(dir) / "manifest.txt");
    mf << "sprites " << set.sprites.size() << "\nsource " << set.source
       << "\nmethod median background, |diff|>threshold, open/close, connected components\n";
    if (!mf)
        throw std::runtime_error("cannot write manifest.txt in " + dir);
}

SpriteSet load_sprites(const std::string &dir)
{
    SpriteSet set;
    set.source = dir;
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(dir, ec)) {
        std::string n = e.path().filename().string();
        if (n.rfind("ped_", 0) == 0 && e.path().extension() == ".png")
            files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto &f : files) {
        cv::Mat img = cv::imread(f, cv::IMREAD_UNCHANGED);
        if (img.empty() || img.type() != CV_8UC4)
            throw std::runtime_error("sprite " + f + " is not an RGBA PNG");
        set.sprites.push_back(make_sprite(img));
    }
    if (set.sprites.empty())
        throw std::runtime_error("no pedestrian sprites (ped_*.png) in " + dir +
                                 ": run tools/setup.sh (tools/setup.d/50-world-assets.sh)");
    return set;
}

std::string default_sprite_dir()
{
    const char *h = std::getenv("CPOBU_HOME");
    if (h && *h)
        return std::string(h) + "/world/sprites";
    const char *home = std::getenv("HOME");
    return std::string(home ? home : ".") + "/.cache/cpobu/world/sprites";
}

} // namespace cpw
