/* Route table and QoS config: a good file parses with its defaults; every
 * kind of bad file is refused with an error that names the file, the line
 * and the key; the QoS built from a route carries its reliability, history
 * depth, deadline and the ignore-local policy. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "cp_err.h"
#include "qos.h"
#include "routes.h"

static cpb_routes_t rt;
static char err[320];

static int parse(const char *text)
{
    FILE *f = fmemopen((void *)(uintptr_t)text, strlen(text), "r");
    assert_non_null(f);
    err[0] = '\0';
    int rc = cpb_routes_parse(&rt, f, "r.conf", err, sizeof err);
    (void)fclose(f);
    return rc;
}

#define GOOD "[route]\nchannel = FUSED_1\ntopic = rt/cpobu/veh1/fused_objects\ntype = fused_objects\n" \
             "direction = lcm_to_dds\n"

static void test_good_file_and_defaults(void **state)
{
    (void)state;
    assert_int_equal(parse("# two routes\n" GOOD "\n[route]\n  channel = CAM_3  # camera\n"
                           "topic = rt/cpobu/veh3/camera_frame\ntype = camera_frame\ndirection = both\n"
                           "reliability = best_effort\nhistory = 2\ndeadline_ms = 100\n"),
                     CP_OK);
    assert_int_equal(rt.n, 2);
    assert_string_equal(rt.r[0].channel, "FUSED_1");
    assert_string_equal(rt.r[0].topic, "rt/cpobu/veh1/fused_objects");
    assert_string_equal(rt.r[0].type->name, "fused_objects");
    assert_int_equal(rt.r[0].dir, CPB_LCM_TO_DDS);
    assert_int_equal(rt.r[0].reliable, 1);
    assert_int_equal(rt.r[0].history, 10);
    assert_int_equal(rt.r[0].deadline_ms, 0);
    assert_string_equal(rt.r[1].channel, "CAM_3");
    assert_int_equal(rt.r[1].dir, CPB_BOTH);
    assert_int_equal(rt.r[1].reliable, 0);
    assert_int_equal(rt.r[1].history, 2);
    assert_int_equal(rt.r[1].deadline_ms, 100);
}

/* Parses text, expects failure and every needle in the message. */
static void bad(const char *text, const char *n1, const char *n2)
{
    int rc = parse(text);
    if (rc == CP_OK || !strstr(err, n1) || (n2 && !strstr(err, n2)))
        fail_msg("config accepted or error unclear: rc=%d err='%s' want '%s' '%s'", rc, err, n1,
                 n2 ? n2 : "");
}

static void test_bad_files_name_the_key(void **state)
{
    (void)state;
    bad(GOOD "reliability = fast\n", "r.conf:1: reliability", "fast");
    bad(GOOD "history = 0\n", "r.conf:6: history", "outside");
    bad(GOOD "history = 1001\n", "history", "outside");
    bad(GOOD "history = ten\n", "history", "not an integer");
    bad(GOOD "deadline_ms = -5\n", "deadline_ms", "outside");
    bad(GOOD "colour = red\n", "r.conf:6", "unknown key 'colour'");
    bad("[route]\ntopic = rt/a\ntype = grant\ndirection = both\n", "channel", "missing");
    bad("[route]\nchannel = A\ntype = grant\ndirection = both\n", "topic", "missing");
    bad("[route]\nchannel = A\ntopic = rt/a\ndirection = both\n", "type", "missing");
    bad("[route]\nchannel = A\ntopic = rt/a\ntype = grant\n", "direction", "missing");
    bad(GOOD "type = jpeg\n", "type: unknown 'jpeg'", "camera_frame");
    bad(GOOD "direction = sideways\n", "direction", "sideways");
    bad(GOOD "channel = FUSED_.*\n", "channel", "FUSED_.*");
    bad(GOOD "channel = A_CHANNEL_NAME_LONGER_THAN_THIRTY_ONE\n", "channel", "plain");
    bad(GOOD "topic = /cpobu/fused\n", "topic", "rt/");
    bad(GOOD "topic = rt/cpobu//fused\n", "topic", "ROS 2");
    bad(GOOD "topic = rt/cpobu/1veh\n", "topic", "ROS 2");
    bad(GOOD "topic = rt/cpobu/fused/\n", "topic", "ROS 2");
    bad(GOOD "topic = rt/cpobu/fu-sed\n", "topic", "ROS 2");
    bad(GOOD "topic = rt/cpobu/a__b\n", "topic", "ROS 2");
    bad(GOOD GOOD, "channel", "already has a route");
    bad(GOOD "[route]\nchannel = OTHER\ntopic = rt/cpobu/veh1/fused_objects\ntype = fused_objects\n"
             "direction = both\n", "topic", "already has a route");
    bad("channel = X\n", "r.conf:1: channel", "outside a [route]");
    bad("[routes]\n", "r.conf:1", "unknown section");
    bad("[route]\nchannel\n", "r.conf:2", "key = value");
    bad("# nothing\n", "r.conf", "no [route]");
    /* Capacity. */
    static char many[CPB_MAX_ROUTES * 160 + 200];
    size_t off = 0;
    for (int i = 0; i <= CPB_MAX_ROUTES; i++)
        off += (size_t)snprintf(many + off, sizeof many - off,
                                "[route]\nchannel = C%d\ntopic = rt/c%d\ntype = grant\ndirection = both\n", i, i);
    bad(many, "[route]", "more than 32 routes");
}

static void test_load_missing_file(void **state)
{
    (void)state;
    assert_int_equal(cpb_routes_load(&rt, "/nonexistent/routes.conf", err, sizeof err), CP_ERR_IO);
    assert_non_null(strstr(err, "/nonexistent/routes.conf"));
}

static void test_name_checks(void **state)
{
    (void)state;
    assert_int_equal(cpb_topic_valid("rt/cpobu/veh1/fused_objects"), CP_OK);
    assert_int_equal(cpb_topic_valid("rt/x"), CP_OK);
    assert_int_equal(cpb_topic_valid("rt/"), CP_ERR_PARSE);
    assert_int_equal(cpb_topic_valid("cpobu/x"), CP_ERR_PARSE);
    assert_int_equal(cpb_channel_valid("VEH_STATE_12"), CP_OK);
    assert_int_equal(cpb_channel_valid(""), CP_ERR_PARSE);
    assert_int_equal(cpb_channel_valid("A B"), CP_ERR_PARSE);
}

static void test_qos_from_route(void **state)
{
    (void)state;
    assert_int_equal(parse(GOOD "reliability = best_effort\nhistory = 3\ndeadline_ms = 250\n"), CP_OK);
    dds_qos_t *q = cpb_qos_create(&rt.r[0]);
    assert_non_null(q);
    dds_reliability_kind_t rk;
    dds_duration_t block;
    assert_true(dds_qget_reliability(q, &rk, &block));
    assert_int_equal(rk, DDS_RELIABILITY_BEST_EFFORT);
    dds_history_kind_t hk;
    int32_t depth;
    assert_true(dds_qget_history(q, &hk, &depth));
    assert_int_equal(hk, DDS_HISTORY_KEEP_LAST);
    assert_int_equal(depth, 3);
    dds_duration_t dl;
    assert_true(dds_qget_deadline(q, &dl));
    assert_int_equal(dl, DDS_MSECS(250));
    dds_ignorelocal_kind_t il;
    assert_true(dds_qget_ignorelocal(q, &il));
    assert_int_equal(il, DDS_IGNORELOCAL_PARTICIPANT);
    dds_delete_qos(q);

    assert_int_equal(parse(GOOD), CP_OK);
    q = cpb_qos_create(&rt.r[0]);
    assert_true(dds_qget_reliability(q, &rk, &block));
    assert_int_equal(rk, DDS_RELIABILITY_RELIABLE);
    assert_int_equal(block, DDS_MSECS(CPB_MAX_BLOCKING_MS));
    assert_true(dds_qget_history(q, &hk, &depth));
    assert_int_equal(depth, 10);
    /* No deadline configured: the policy stays unset (infinite). */
    assert_false(dds_qget_deadline(q, &dl) && dl != DDS_INFINITY);
    dds_delete_qos(q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_file_and_defaults),
        cmocka_unit_test(test_bad_files_name_the_key),
        cmocka_unit_test(test_load_missing_file),
        cmocka_unit_test(test_name_checks),
        cmocka_unit_test(test_qos_from_route),
    };
    return cmocka_run_group_tests_name("dds_routes", tests, NULL, NULL);
}
