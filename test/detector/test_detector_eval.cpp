/* cp-eval end to end: the tiny hand-labelled set (test/detector/data/tiny)
 * against values worked by hand, the real registry images with hand-drawn
 * boxes (data/real_gt.json), the PR plot and drawn images, and bad inputs
 * (exit 2, one-line error).
 *
 * Tiny set by hand (score 0.25, IoU 0.5): image 1: 0.95 TP (IoU 1), 0.6 TP
 * (IoU 720/880 = 0.818182), 0.3 FP (duplicate), 0.5 ignored (IoU 0.9 with
 * the crowd box); image 2: 0.2 below the score (TP at IoU 1 for AP), 0.9
 * ignored (IoU 380/420 with the ignore box), the car filtered out; image 3:
 * 0.4 FP. So n_gt 3, n_det 4, tp 2: precision 0.5, recall 2/3, F1 4/7,
 * mean IoU (1 + 0.818182)/2 = 0.909091. AP over T T F F T (scores .95 .6 .4
 * .3 .2): precision 1 1 2/3 1/2 3/5 at recall 1/3 2/3 2/3 2/3 1, monotone
 * 1 1 2/3 3/5 3/5, AP = (1 + 1 + 0.6)/3 = 0.866667. */
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <cjson/cJSON.h>

#include "testdata.h"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
}

static std::string g_bin, g_data, g_err, g_tmp;

/* Runs cp-eval itself (fork and exec, no shell) with the space-separated
 * arguments, stdout captured, stderr to g_err; its exit status, -1 if it
 * did not exit. */
static int run(const std::string &args, std::string &out)
{
    std::vector<std::string> words{g_bin};
    std::istringstream in(args);
    for (std::string w; in >> w;)
        words.push_back(w);
    std::vector<char *> argv;
    for (std::string &w : words)
        argv.push_back(w.data());
    argv.push_back(nullptr);
    int fd[2];
    if (pipe(fd) != 0)
        return -1;
    const pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        const int err = open(g_err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (err < 0 || dup2(fd[1], 1) < 0 || dup2(err, 2) < 0)
            _exit(127);
        close(fd[0]);
        execv(argv[0], argv.data());
        _exit(127);
    }
    close(fd[1]);
    char buf[4096];
    ssize_t k;
    out.clear();
    while ((k = read(fd[0], buf, sizeof buf)) > 0)
        out.append(buf, static_cast<std::size_t>(k));
    close(fd[0]);
    int st = 0;
    if (waitpid(pid, &st, 0) != pid)
        return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static double num(cJSON *j, const char *key)
{
    cJSON *v = cJSON_GetObjectItemCaseSensitive(j, key);
    if (!cJSON_IsNumber(v)) {
        print_error("key %s missing\n", key);
        fail();
    }
    return v->valuedouble;
}

static void near(double a, double b, double tol, const char *what)
{
    if (std::fabs(a - b) > tol) {
        print_error("%s: expected %.6f, got %.6f\n", what, b, a);
        fail();
    }
}

static void test_tiny_hand_values(void **)
{
    std::string out;
    const std::string base = "--images " + g_data + "/tiny --gt " + g_data + "/tiny/gt.json --dets " + g_data +
                             "/tiny/dets.json";
    assert_int_equal(run(base, out), 0);
    cJSON *j = cJSON_Parse(out.c_str());
    assert_non_null(j);
    near(num(j, "precision"), 0.5, 1e-6, "precision");
    near(num(j, "recall"), 2.0 / 3.0, 1e-6, "recall");
    near(num(j, "f1"), 4.0 / 7.0, 1e-6, "f1");
    near(num(j, "mean_iou"), (1.0 + 720.0 / 880.0) / 2.0, 1e-6, "mean_iou");
    near(num(j, "ap50"), 2.6 / 3.0, 1e-6, "ap50");
    near(num(j, "n_images"), 3, 0, "n_images");
    near(num(j, "n_gt"), 3, 0, "n_gt");
    near(num(j, "n_det"), 4, 0, "n_det");
    near(num(j, "n_ignored_gt"), 2, 0, "n_ignored_gt");
    near(num(j, "n_ignored_det"), 2, 0, "n_ignored_det");
    cJSON_Delete(j);
    /* At score 0.1 the 0.2 hit counts: tp 3 of n_det 5. */
    assert_int_equal(run(base + " --score 0.1", out), 0);
    j = cJSON_Parse(out.c_str());
    assert_non_null(j);
    near(num(j, "tp"), 3, 0, "tp");
    near(num(j, "n_det"), 5, 0, "n_det");
    near(num(j, "recall"), 1.0, 1e-9, "recall");
    near(num(j, "precision"), 0.6, 1e-6, "precision");
    near(num(j, "ap50"), 2.6 / 3.0, 1e-6, "ap50 (independent of --score)");
    cJSON_Delete(j);
    /* Category car: one box, no detection of it but the filtered one -> that one. */
    assert_int_equal(run(base + " --category car", out), 0);
    j = cJSON_Parse(out.c_str());
    assert_non_null(j);
    near(num(j, "n_gt"), 1, 0, "n_gt car");
    near(num(j, "tp"), 1, 0, "tp car");
    cJSON_Delete(j);
}

static void test_real_images(void **)
{
    std::string out;
    char dir[] = "/tmp/cp_eval_draw_XXXXXX";
    assert_non_null(mkdtemp(dir));
    const std::string d = dir;
    const std::string args = "--images " + cp_cache_dir() + "/testdata --gt " + g_data + "/real_gt.json --plot " + d +
                             "/pr.png --draw " + d + " --save-dets " + d + "/dets.json";
    assert_int_equal(run(args, out), 0);
    cJSON *j = cJSON_Parse(out.c_str());
    assert_non_null(j);
    /* YOLOv3-tiny at 416 finds the five large people (measured: recall 1.0,
     * precision 0.714, AP50 0.967); a broken pipeline would not. */
    assert_true(num(j, "recall") >= 0.8);
    assert_true(num(j, "precision") >= 0.5);
    assert_true(num(j, "ap50") >= 0.8);
    assert_true(num(j, "mean_iou") >= 0.6);
    near(num(j, "n_gt"), 5, 0, "n_gt");
    cJSON_Delete(j);
    struct stat st;
    assert_int_equal(stat((d + "/pr.png").c_str(), &st), 0);
    assert_true(st.st_size > 1000);
    assert_int_equal(stat((d + "/1.jpg").c_str(), &st), 0);
    assert_int_equal(stat((d + "/2.jpg").c_str(), &st), 0);
    /* The saved results read back give the same metrics. */
    std::string again;
    assert_int_equal(run("--images " + cp_cache_dir() + "/testdata --gt " + g_data + "/real_gt.json --dets " + d +
                             "/dets.json",
                         again),
                     0);
    cJSON *a = cJSON_Parse(out.c_str()), *b = cJSON_Parse(again.c_str());
    near(num(b, "ap50"), num(a, "ap50"), 1e-4, "ap50 round trip");
    near(num(b, "recall"), num(a, "recall"), 1e-9, "recall round trip");
    cJSON_Delete(a);
    cJSON_Delete(b);
    for (const char *f : {"/pr.png", "/1.jpg", "/2.jpg", "/dets.json"})
        std::remove((d + f).c_str());
    rmdir(dir);
}

static void test_bad_inputs(void **)
{
    std::string out;
    const std::string t = g_data + "/tiny";
    FILE *f = fopen((g_tmp + "/bad.json").c_str(), "w");
    fputs("{\"images\": [", f);
    fclose(f);
    f = fopen((g_tmp + "/badres.json").c_str(), "w");
    fputs("[{\"image_id\": 99, \"bbox\": [0,0,1,1], \"score\": 0.5}]", f);
    fclose(f);
    f = fopen((g_tmp + "/badbox.json").c_str(), "w");
    fputs("[{\"image_id\": 1, \"bbox\": [0,0,-1,1], \"score\": 0.5}]", f);
    fclose(f);
    const char *cases[] = {
        "",                                                        /* nothing */
        "--images /nonexistent --gt x.json",                       /* no folder */
        "--bogus 1",                                               /* unknown option */
        "--score",                                                 /* missing value */
    };
    for (const char *c : cases)
        assert_int_equal(run(c, out), 2);
    const std::string gt = " --gt " + t + "/gt.json";
    const std::string more[] = {
        "--images " + t + " --gt /nonexistent.json",
        "--images " + t + " --gt " + g_tmp + "/bad.json",
        "--images " + t + gt + " --dets " + g_tmp + "/badres.json",
        "--images " + t + gt + " --dets " + g_tmp + "/badbox.json",
        "--images " + t + gt + " --dets " + t + "/gt.json",         /* not a results array */
        "--images " + t + gt + " --score 2",
        "--images " + t + gt + " --category bicycle",
        "--images " + t + gt + " --model /nonexistent.cfg",
        "--images " + t + gt + " --model nosuchname",
        "--images " + t + gt + " --set tile_rows=9",
        "--images " + t + gt + " --set nosuchkey=1",
        "--images /tmp --gt " + t + "/gt.json",                    /* images missing: model run */
        "--images " + t + gt + " --dets " + t + "/dets.json --model yolov3-tiny",
    };
    for (const std::string &c : more) {
        const int rc = run(c, out);
        if (rc != 2) {
            print_error("cp-eval %s: exit %d, expected 2\n", c.c_str(), rc);
            fail();
        }
        /* One line on stderr naming the problem. */
        FILE *e = fopen(g_err.c_str(), "r");
        assert_non_null(e);
        char line[1024] = "";
        int lines = 0;
        while (fgets(line, sizeof line, e))
            ++lines;
        fclose(e);
        if (lines != 1) {
            print_error("cp-eval %s: %d stderr lines\n", c.c_str(), lines);
            fail();
        }
    }
    std::remove((g_tmp + "/bad.json").c_str());
    std::remove((g_tmp + "/badres.json").c_str());
    std::remove((g_tmp + "/badbox.json").c_str());
}

int main(void)
{
    const char *b = std::getenv("CPOBU_BUILD_DIR"), *s = std::getenv("CPOBU_SOURCE_DIR");
    if (!b || !s) {
        std::fprintf(stderr, "CPOBU_BUILD_DIR / CPOBU_SOURCE_DIR not set (run through ctest)\n");
        return 1;
    }
    g_bin = std::string(b) + "/bin/cp-eval";
    g_data = std::string(s) + "/test/detector/data";
    char tmp[] = "/tmp/cp_eval_test_XXXXXX";
    if (!mkdtemp(tmp))
        return 1;
    g_tmp = tmp;
    g_err = g_tmp + "/stderr";
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tiny_hand_values),
        cmocka_unit_test(test_real_images),
        cmocka_unit_test(test_bad_inputs),
    };
    const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
    std::remove(g_err.c_str());
    rmdir(g_tmp.c_str());
    return rc;
}
