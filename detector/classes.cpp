/* Parsing of a person-class list. */
#include "classes.h"

#include <cerrno>
#include <cstdlib>

namespace cpd {

int parse_class_set(const char *text, ClassSet &out)
{
    ClassSet s;
    s.n = 0;
    const char *p = text;
    while (*p) {
        char *end = nullptr;
        errno = 0;
        const long v = std::strtol(p, &end, 10);
        if (end == p || errno != 0 || v < 0 || v > 1000 || s.n >= ClassSet::kMax)
            return -1;
        s.ids[s.n++] = static_cast<int>(v);
        p = end;
        if (*p == ',')
            ++p;
        else if (*p != '\0')
            return -1;
    }
    if (s.n == 0)
        return -1;
    out = s;
    return 0;
}

} // namespace cpd
