/* Where tools/setup.sh put the registry test images and models. */
#ifndef CP_TEST_DETECTOR_TESTDATA_H
#define CP_TEST_DETECTOR_TESTDATA_H

#include <cstdlib>
#include <string>

inline std::string cp_cache_dir()
{
    const char *home = std::getenv("CPOBU_HOME");
    if (home && *home)
        return home;
    const char *h = std::getenv("HOME");
    return std::string(h && *h ? h : ".") + "/.cache/cpobu";
}

inline std::string cp_testdata(const char *name)
{
    return cp_cache_dir() + "/testdata/" + name;
}

#endif
