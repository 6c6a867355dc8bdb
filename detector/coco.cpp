/* COCO ground truth and results through cJSON. */
#include "coco.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <unordered_map>

#include <cjson/cJSON.h>

#include "cp_err.h"

namespace cpd {

namespace {

struct JsonDel {
    void operator()(cJSON *j) const { cJSON_Delete(j); }
};
using Json = std::unique_ptr<cJSON, JsonDel>;

int read_file(const std::string &path, std::string &text, std::string &err)
{
    FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) {
        err = "cannot open " + path;
        return CP_ERR_IO;
    }
    char buf[65536];
    std::size_t k;
    text.clear();
    constexpr std::size_t kMaxBytes = 512u << 20;   /* far beyond any COCO file we read */
    while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) {
        if (text.size() + k > kMaxBytes) {
            std::fclose(f);
            err = path + ": larger than " + std::to_string(kMaxBytes) + " bytes";
            return CP_ERR_RANGE;
        }
        text.append(buf, k);
    }
    const bool bad = std::ferror(f) != 0;
    std::fclose(f);
    if (bad) {
        err = "read error on " + path;
        return CP_ERR_IO;
    }
    return 0;
}

int parse(const std::string &path, Json &out, std::string &err)
{
    std::string text;
    const int rc = read_file(path, text, err);
    if (rc < 0)
        return rc;
    out.reset(cJSON_ParseWithLength(text.data(), text.size()));
    if (!out) {
        const char *at = cJSON_GetErrorPtr();
        const long off = at ? static_cast<long>(at - text.data()) : -1;
        err = path + ": not valid JSON" + (off >= 0 ? " (near byte " + std::to_string(off) + ")" : "");
        return CP_ERR_PARSE;
    }
    return 0;
}

bool get_number(const cJSON *o, const char *key, double &v)
{
    const cJSON *j = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsNumber(j) || !std::isfinite(j->valuedouble))
        return false;
    v = j->valuedouble;
    return true;
}

/* A whole number within [lo, hi], checked before any cast (a double out of
 * the target type's range is undefined behaviour to cast). */
bool get_whole(const cJSON *o, const char *key, long long lo, long long hi, long long &v)
{
    double d;
    if (!get_number(o, key, d) || d != std::floor(d) || d < static_cast<double>(lo) || d > static_cast<double>(hi))
        return false;
    v = static_cast<long long>(d);
    return true;
}

constexpr long long kIdMax = 1LL << 52;   /* ids exact in a double */
constexpr long long kIntMax = 2147483647LL;
constexpr long long kSideMax = 1LL << 20;

bool get_bbox(const cJSON *o, Box &b)
{
    const cJSON *bb = cJSON_GetObjectItemCaseSensitive(o, "bbox");
    if (!cJSON_IsArray(bb) || cJSON_GetArraySize(bb) != 4)
        return false;
    double v[4];
    for (int i = 0; i < 4; ++i) {
        const cJSON *e = cJSON_GetArrayItem(bb, i);
        if (!cJSON_IsNumber(e) || !std::isfinite(e->valuedouble))
            return false;
        v[i] = e->valuedouble;
    }
    if (v[2] < 0 || v[3] < 0)
        return false;
    b.x = static_cast<float>(v[0]);
    b.y = static_cast<float>(v[1]);
    b.w = static_cast<float>(v[2]);
    b.h = static_cast<float>(v[3]);
    return true;
}

bool flag(const cJSON *o, const char *key)
{
    const cJSON *j = cJSON_GetObjectItemCaseSensitive(o, key);
    return (cJSON_IsNumber(j) && j->valuedouble != 0) || cJSON_IsTrue(j);
}

} // namespace

int coco_load_gt(const std::string &path, const std::string &category, CocoGt &out, std::string &err)
{
    Json root;
    int rc = parse(path, root, err);
    if (rc < 0)
        return rc;
    const cJSON *images = cJSON_GetObjectItemCaseSensitive(root.get(), "images");
    const cJSON *anns = cJSON_GetObjectItemCaseSensitive(root.get(), "annotations");
    const cJSON *cats = cJSON_GetObjectItemCaseSensitive(root.get(), "categories");
    if (!cJSON_IsArray(images) || !cJSON_IsArray(anns) || !cJSON_IsArray(cats)) {
        err = path + ": not COCO ground truth (needs arrays images, annotations, categories)";
        return CP_ERR_PARSE;
    }
    out = CocoGt();
    const cJSON *c;
    cJSON_ArrayForEach(c, cats)
    {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(c, "name");
        long long id;
        if (cJSON_IsString(name) && category == name->valuestring && get_whole(c, "id", 0, kIntMax, id))
            out.category_id = static_cast<int>(id);
    }
    if (out.category_id < 0) {
        err = path + ": no category named '" + category + "'";
        return CP_ERR_PARSE;
    }
    std::unordered_map<long long, std::size_t> index;
    int k = 0;
    const cJSON *im;
    cJSON_ArrayForEach(im, images)
    {
        CocoImage ci;
        long long id, w = 0, h = 0;
        const cJSON *fn = cJSON_GetObjectItemCaseSensitive(im, "file_name");
        if (!get_whole(im, "id", -kIdMax, kIdMax, id) || !cJSON_IsString(fn) || !fn->valuestring[0]) {
            err = path + ": images[" + std::to_string(k) + "] needs a whole-number id and a file_name";
            return CP_ERR_PARSE;
        }
        if ((cJSON_GetObjectItemCaseSensitive(im, "width") && !get_whole(im, "width", 0, kSideMax, w)) ||
            (cJSON_GetObjectItemCaseSensitive(im, "height") && !get_whole(im, "height", 0, kSideMax, h))) {
            err = path + ": images[" + std::to_string(k) + "]: width and height must be whole numbers in [0, " +
                  std::to_string(kSideMax) + "]";
            return CP_ERR_PARSE;
        }
        ci.id = id;
        ci.file_name = fn->valuestring;
        ci.width = static_cast<int>(w);
        ci.height = static_cast<int>(h);
        if (index.count(ci.id)) {
            err = path + ": images[" + std::to_string(k) + "]: duplicate id " + std::to_string(ci.id);
            return CP_ERR_PARSE;
        }
        index[ci.id] = out.images.size();
        out.images.push_back(std::move(ci));
        ++k;
    }
    k = 0;
    const cJSON *a;
    cJSON_ArrayForEach(a, anns)
    {
        long long img, cat, aid = k;
        GtBox g;
        if (!get_whole(a, "image_id", -kIdMax, kIdMax, img) || !get_whole(a, "category_id", -kIntMax, kIntMax, cat) ||
            !get_bbox(a, g.box) ||
            (cJSON_GetObjectItemCaseSensitive(a, "id") && !get_whole(a, "id", -kIntMax, kIntMax, aid))) {
            err = path + ": annotations[" + std::to_string(k) +
                  "] needs whole-number image_id, category_id (and id) and bbox [x,y,w,h] (w,h >= 0)";
            return CP_ERR_PARSE;
        }
        ++k;
        if (cat != out.category_id)
            continue;
        const auto it = index.find(img);
        if (it == index.end()) {
            err = path + ": annotations[" + std::to_string(k - 1) + "]: unknown image_id " + std::to_string(img);
            return CP_ERR_PARSE;
        }
        g.id = static_cast<int>(aid);
        g.box.score = 1.0f;
        g.ignore = flag(a, "iscrowd") || flag(a, "ignore");
        out.n_ignored += g.ignore;
        out.images[it->second].gt.push_back(g);
    }
    return 0;
}

int coco_load_results(const std::string &path, const CocoGt &gt, std::vector<std::vector<Box>> &dets,
                      std::string &err)
{
    Json root;
    int rc = parse(path, root, err);
    if (rc < 0)
        return rc;
    if (!cJSON_IsArray(root.get())) {
        err = path + ": not a COCO results file (needs a JSON array)";
        return CP_ERR_PARSE;
    }
    std::unordered_map<long long, std::size_t> index;
    for (std::size_t i = 0; i < gt.images.size(); ++i)
        index[gt.images[i].id] = i;
    dets.assign(gt.images.size(), {});
    int k = 0;
    const cJSON *r;
    cJSON_ArrayForEach(r, root.get())
    {
        long long img, cat = gt.category_id;
        double score;
        Box b;
        if (!get_whole(r, "image_id", -kIdMax, kIdMax, img) || !get_number(r, "score", score) || !get_bbox(r, b) ||
            (cJSON_GetObjectItemCaseSensitive(r, "category_id") && !get_whole(r, "category_id", -kIntMax, kIntMax, cat))) {
            err = path + ": result[" + std::to_string(k) + "] needs a whole-number image_id, bbox [x,y,w,h] and score";
            return CP_ERR_PARSE;
        }
        const auto it = index.find(img);
        if (it == index.end()) {
            err = path + ": result[" + std::to_string(k) + "]: image_id " + std::to_string(img) +
                  " is not in the ground truth";
            return CP_ERR_PARSE;
        }
        ++k;
        if (cat != gt.category_id)
            continue;
        b.score = static_cast<float>(score);
        dets[it->second].push_back(b);
    }
    return 0;
}

int coco_write_results(const std::string &path, const CocoGt &gt, const std::vector<std::vector<Box>> &dets,
                       std::string &err)
{
    FILE *f = std::fopen(path.c_str(), "w");
    if (!f) {
        err = "cannot write " + path;
        return CP_ERR_IO;
    }
    std::fputs("[", f);
    bool first = true;
    for (std::size_t i = 0; i < gt.images.size() && i < dets.size(); ++i)
        for (const Box &b : dets[i]) {
            std::fprintf(f, "%s\n{\"image_id\": %lld, \"category_id\": %d, \"bbox\": [%.2f, %.2f, %.2f, %.2f], \"score\": %.5f}",
                         first ? "" : ",", gt.images[i].id, gt.category_id, static_cast<double>(b.x),
                         static_cast<double>(b.y), static_cast<double>(b.w), static_cast<double>(b.h),
                         static_cast<double>(b.score));
            first = false;
        }
    std::fputs("\n]\n", f);
    if (std::fclose(f) != 0) {
        err = "write error on " + path;
        return CP_ERR_IO;
    }
    return 0;
}

} // namespace cpd
