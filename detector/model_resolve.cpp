/* Model names and paths -> ModelSpec (rules in model_resolve.h). */
#include "model_resolve.h"

#include <cstdlib>
#include <cstring>
#include <sys/stat.h>

#include "cp_err.h"

namespace cpd {

namespace {

bool is_file(const std::string &p)
{
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool ends_with(const std::string &s, const char *suf)
{
    const std::size_t n = std::strlen(suf);
    return s.size() >= n && s.compare(s.size() - n, n, suf) == 0;
}

std::string stem(const std::string &p)
{
    const std::size_t dot = p.rfind('.');
    const std::size_t slash = p.rfind('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return p;
    return p.substr(0, dot);
}

int need(const std::string &p, const char *what, std::string &err)
{
    if (is_file(p))
        return 0;
    err = std::string(what) + " not found: " + p + " (run tools/setup.sh, or pass --model PATH)";
    return CP_ERR_IO;
}

} // namespace

std::string models_dir(const char *cfg)
{
    if (cfg && *cfg)
        return cfg;
    const char *home = std::getenv("CPOBU_HOME");
    if (home && *home)
        return std::string(home) + "/models";
    const char *h = std::getenv("HOME");
    return std::string(h && *h ? h : ".") + "/.cache/cpobu/models";
}

int resolve_model(const char *name_or_path, const char *models_dir_cfg, int input,
                  const char *person_classes, ModelSpec &out, std::string &err)
{
    ModelSpec s;
    const std::string arg = name_or_path ? name_or_path : "";
    const std::string dir = models_dir(models_dir_cfg);
    s.name = arg;
    if (arg == "yolov3-tiny") {
        s.family = Family::DarknetYolo;
        s.file_a = dir + "/yolov3-tiny.cfg";
        s.file_b = dir + "/yolov3-tiny.weights";
    } else if (arg == "yolov8-fall") {
        s.family = Family::Yolov8Onnx;
        s.file_a = dir + "/yolov8s-fall-opencv.onnx";
        s.input = 640;
        s.persons.ids[0] = 0;
        s.persons.ids[1] = 1;
        s.persons.n = 2;
    } else if (ends_with(arg, ".cfg") || ends_with(arg, ".weights")) {
        s.family = Family::DarknetYolo;
        s.file_a = stem(arg) + ".cfg";
        s.file_b = stem(arg) + ".weights";
    } else if (ends_with(arg, ".onnx")) {
        s.family = Family::Yolov8Onnx;
        s.file_a = arg;
        s.input = 640;
    } else if (ends_with(arg, ".pb")) {
        s.family = Family::SsdTf;
        s.file_a = arg;
        s.file_b = stem(arg) + ".pbtxt";
        s.input = 300;
        s.persons.ids[0] = 1;
    } else {
        err = "unknown model '" + arg +
              "': a name (yolov3-tiny, yolov8-fall) or a path ending .cfg, .weights, .onnx or .pb";
        return CP_ERR_ARG;
    }
    int rc = need(s.file_a, "model file", err);
    if (rc == 0 && !s.file_b.empty())
        rc = need(s.file_b, "model file", err);
    if (rc < 0)
        return rc;
    if (input > 0)
        s.input = input;
    if (person_classes && *person_classes && parse_class_set(person_classes, s.persons) < 0) {
        err = std::string("person_classes '") + person_classes + "' is not a list like 0 or 0,1";
        return CP_ERR_ARG;
    }
    out = s;
    return 0;
}

} // namespace cpd
