/* Dataset folders, layout documented in README.md:
 *   DIR/dataset.json        index: format "cpobu-dataset" v1, rates, cameras
 *   DIR/scenario.json       the scenario as read
 *   DIR/poses.csv           every vehicle's state at every tick
 *   DIR/cam_<id>/NNNNNN.jpg frames of vehicle <id>'s camera
 *   DIR/cam_<id>.json       COCO ground truth of those frames, with camera
 *                           models; `cp-eval --images DIR/cam_<id> --gt DIR/cam_<id>.json`
 * The writer is export mode; the reader feeds replay mode. */
#ifndef CPW_DATASET_H
#define CPW_DATASET_H

#include "scenario.h"
#include "simulation.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

struct cJSON;

namespace cpw {

constexpr int kDatasetVersion = 1;

std::string camera_name(int vehicle_id); /* "cam_<id>" */

class DatasetWriter {
public:
    /* Creates dir (must be empty or absent); throws std::runtime_error. */
    DatasetWriter(const std::string &dir, const Scenario &sc, uint64_t seed);
    ~DatasetWriter();
    DatasetWriter(const DatasetWriter &) = delete;
    DatasetWriter &operator=(const DatasetWriter &) = delete;
    void add_states(const std::vector<StateRecord> &states);
    void add_frame(const FrameRecord &f);
    /* Writes the COCO files and dataset.json. */
    void finish(long ticks);

private:
    struct Camera;
    std::string dir_;
    const Scenario &sc_;
    uint64_t seed_;
    std::FILE *poses_ = nullptr;
    std::map<int, std::unique_ptr<Camera>> cams_;
};

/* A dataset read back: everything but the JPEG bytes, which are read from
 * disk when a frame is published. */
struct Dataset {
    std::string dir;
    std::string name;
    double rate_hz = 10, camera_hz = 10;
    long ticks = 0;
    std::vector<std::vector<StateRecord>> states;        /* per tick */
    std::vector<std::vector<FrameRecord>> frames;        /* per tick, jpeg empty */
    std::vector<std::vector<std::string>> frame_files;   /* per tick, parallel to frames */
};

/* Reads a dataset folder; throws std::runtime_error naming file and field.
 * Bounded: no allocation is sized by a declared count (ticks), every file is
 * read up to a size limit, every numeric field is finite and in range before
 * it is cast, and every file it names stays inside dir. */
Dataset load_dataset(const std::string &dir);

/* Export mode: steps sim as fast as possible, writing every tick's states
 * and every camera frame until each camera has max_frames frames (or the
 * scenario's duration when max_frames <= 0). Returns the ticks run. */
long run_export(Simulation &sim, const Scenario &sc, const std::string &dir, long max_frames);

/* Reads a whole file of at most max_bytes into bytes; throws on failure or
 * when the file is larger. */
std::vector<unsigned char> read_file_bytes(const std::string &path, std::size_t max_bytes);

} // namespace cpw

#endif
