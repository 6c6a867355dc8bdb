/* The set of model class ids that mean "person" for one model (COCO: 0; the
 * two-class fall model: both Normal and Fall; the SSD person model: 1). */
#ifndef CP_DETECT_CLASSES_H
#define CP_DETECT_CLASSES_H

namespace cpd {

struct ClassSet {
    static constexpr int kMax = 8;
    int ids[kMax] = {0};
    int n = 1;
    bool has(int c) const
    {
        for (int i = 0; i < n; ++i)
            if (ids[i] == c)
                return true;
        return false;
    }
};

/* Parses "0" or "0,1" into out. Returns 0, or -1 for malformed text. */
int parse_class_set(const char *text, ClassSet &out);

} // namespace cpd

#endif
