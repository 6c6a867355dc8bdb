/* COCO-format files (cocodataset.org "Data format"): ground truth
 * (images[].id/file_name/width/height, annotations[].image_id/category_id/
 * bbox [x,y,w,h]/iscrowd, categories[].id/name) and results (a JSON array of
 * {image_id, category_id, bbox, score}). Annotations marked iscrowd: 1 or
 * ignore: 1 are kept as ignored boxes (metrics.h). Parsed with cJSON; every
 * malformed field is a one-line error naming it. */
#ifndef CP_DETECT_COCO_H
#define CP_DETECT_COCO_H

#include <string>
#include <vector>

#include "metrics.h"

namespace cpd {

struct CocoImage {
    long long id = 0;
    std::string file_name;    /* relative to the images folder */
    int width = 0, height = 0;
    std::vector<GtBox> gt;    /* boxes of the chosen category */
};

struct CocoGt {
    int category_id = -1;
    std::vector<CocoImage> images;
    long long n_ignored = 0;  /* iscrowd / ignore boxes */
};

/* Reads ground truth for the category named category. Returns 0, or
 * CP_ERR_IO / CP_ERR_PARSE with err set. */
int coco_load_gt(const std::string &path, const std::string &category, CocoGt &out, std::string &err);

/* Reads a results file; dets[k] gets the results of gt.images[k] of the
 * ground truth's category (results for unknown image ids are an error).
 * Returns 0, or CP_ERR_IO / CP_ERR_PARSE with err set. */
int coco_load_results(const std::string &path, const CocoGt &gt, std::vector<std::vector<Box>> &dets,
                      std::string &err);

/* Writes results (the same array format) for gt.images and dets. */
int coco_write_results(const std::string &path, const CocoGt &gt, const std::vector<std::vector<Box>> &dets,
                       std::string &err);

} // namespace cpd

#endif
