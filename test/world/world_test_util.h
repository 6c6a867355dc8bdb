/* Shared helpers of the cp-world tests (include it after every other header): cmocka includes for C++, synthetic
 * sprites (test data only: the renderer gets real silhouettes at run time),
 * and a small scenario builder. */
#ifndef CPW_TEST_UTIL_H
#define CPW_TEST_UTIL_H

#include "sprites.h"

#include <opencv2/imgproc.hpp>

#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <string>
/* cmocka last: its fail() macro clashes with std::basic_ios::fail */
extern "C" {
#include <cmocka.h>
}

/* One solid upright ellipse silhouette, 40 x 120 px, mid-grey. */
inline cpw::SpriteSet synthetic_sprites()
{
    cv::Mat rgba(120, 40, CV_8UC4, cv::Scalar(0, 0, 0, 0));
    cv::ellipse(rgba, cv::Point(20, 60), cv::Size(19, 59), 0, 0, 360, cv::Scalar(60, 70, 80, 255), -1);
    cpw::SpriteSet s;
    s.sprites.push_back(cpw::make_sprite(rgba));
    s.source = "synthetic";
    return s;
}

/* A scenario document with the given vehicles / pedestrians JSON arrays. */
/* extra: more top-level "key":value, pairs (not name/seed/duration_s/rate_hz/camera_hz). */
inline std::string scenario_doc(const std::string &vehicles, const std::string &pedestrians,
                                const std::string &extra = "", const std::string &camera_hz = "10")
{
    return std::string("{\"format\":\"cpobu-scenario\",\"version\":1,\"name\":\"t\",\"seed\":7,"
                       "\"duration_s\":1,\"rate_hz\":10,\"camera_hz\":") +
           camera_hz + "," + extra + "\"vehicles\":" + vehicles + ",\"pedestrians\":" + pedestrians + "}";
}

#endif
