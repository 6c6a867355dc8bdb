// cp-world's dataset reader (replay mode) on arbitrary folders: the input
// is dataset.json, poses.csv and cam_1.json separated by NUL bytes, written
// to a scratch folder. The reader promises a Dataset or std::runtime_error
// naming file and field, with nothing sized by the declared tick count;
// anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "dataset.h"
#include "fuzz_util.h"

static std::string dir;

static void put(const std::string &name, const uint8_t *d, size_t n)
{
    std::FILE *f = std::fopen((dir + "/" + name).c_str(), "wb");
    if (!f)
        abort();
    if (n && std::fwrite(d, 1, n, f) != n)
        abort();
    std::fclose(f);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (dir.empty()) {
        dir = std::string(access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") + "/cpobu-fuzz-ds-" +
              std::to_string(getpid());
        mkdir(dir.c_str(), 0700);
        mkdir((dir + "/cam_1").c_str(), 0700);
    }
    if (size > 1 << 20)
        return 0;
    static const char *const names[] = {"dataset.json", "poses.csv", "cam_1.json"};
    size_t at = 0;
    for (int k = 0; k < 3; ++k) {
        const uint8_t *nul = at < size ? static_cast<const uint8_t *>(std::memchr(data + at, 0, size - at)) : nullptr;
        size_t end = nul ? static_cast<size_t>(nul - data) : size;
        put(names[k], data + at, end - at);
        at = end < size ? end + 1 : size;
    }
    try {
        cpw::Dataset ds = cpw::load_dataset(dir);
        /* No vector is sized by the declared tick count (the reader's bound),
         * and what was read stays within it. */
        FZ_CHECK(ds.ticks >= 1 && ds.states.size() <= static_cast<size_t>(ds.ticks) &&
                 ds.frames.size() == ds.frame_files.size());
    } catch (const std::runtime_error &) {
    }
    return 0;
}
