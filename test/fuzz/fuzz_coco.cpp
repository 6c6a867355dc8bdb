// The detector's COCO readers on arbitrary files: ground truth, then a
// results file against it (the input splits at its first NUL byte). They
// promise a return code with a message, never an exception or a crash.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "coco.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 20)
        return 0;
    const uint8_t *nul = static_cast<const uint8_t *>(std::memchr(data, 0, size));
    size_t gt_len = nul ? static_cast<size_t>(nul - data) : size;
    std::string err;
    cpd::CocoGt gt;
    const char *p = fz_scratch_file(data, gt_len, ".gt.json");
    if (!p || cpd::coco_load_gt(p, "person", gt, err) != 0)
        return 0;
    for (const auto &im : gt.images)
        FZ_CHECK(im.width >= 0 && im.height >= 0);
    if (!nul)
        return 0;
    std::vector<std::vector<cpd::Box>> dets;
    p = fz_scratch_file(nul + 1, size - gt_len - 1, ".res.json");
    if (p && cpd::coco_load_results(p, gt, dets, err) == 0)
        FZ_CHECK(dets.size() == gt.images.size());
    return 0;
}
