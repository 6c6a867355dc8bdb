/* The neighbour table: one entry per vehicle with its newest beacon and its
 * link evidence; a full table gives the entry silent longest to a new
 * vehicle, whose link evidence starts afresh; silent vehicles are not live. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "cp_log.h"
#include "neighbours.h"

static cp_beacon_t beacon(int32_t id, int64_t seq)
{
    cp_beacon_t b;
    memset(&b, 0, sizeof b);
    b.vehicle_id = id;
    b.seq = seq;
    b.x = 10.0 * id;
    return b;
}

static void test_one_entry_per_vehicle(void **state)
{
    (void)state;
    static nbr_table_t t;
    nbr_init(&t, 0.0, 1e9);
    cp_beacon_t b = beacon(7, 10);
    nbr_entry_t *a = nbr_observe(&t, &b, 100, LINK_EST_UNCOUNTED);
    b = beacon(7, 12);                      /* seq 11 lost */
    b.x = 99.0;
    nbr_entry_t *a2 = nbr_observe(&t, &b, 200, LINK_EST_UNCOUNTED);
    assert_ptr_equal(a, a2);
    assert_true(a->last.x == 99.0);
    assert_int_equal(a->last_rx_ns, 200);
    int expected, received;
    link_est_counts(&a->link, &expected, &received);
    assert_int_equal(expected, 3);
    assert_int_equal(received, 2);
    assert_ptr_equal(nbr_live(&t, 7, 250, 50), a);
    assert_null(nbr_live(&t, 7, 251, 50));   /* silent longer than 50 ns */
    assert_null(nbr_live(&t, 8, 200, 50));   /* never heard */
}

static void test_full_table_evicts_silent_longest(void **state)
{
    (void)state;
    static nbr_table_t t;
    nbr_init(&t, 0.0, 1e9);
    for (int id = 0; id < OBU_MAX_NEIGHBOURS; id++) {
        cp_beacon_t b = beacon(id, 0);
        /* vehicle 5 is heard first, then the rest; later all but 5 again */
        assert_non_null(nbr_observe(&t, &b, id == 5 ? 1 : 10 + id, LINK_EST_UNCOUNTED));
    }
    for (int id = 0; id < OBU_MAX_NEIGHBOURS; id++)
        if (id != 5) {
            cp_beacon_t b = beacon(id, 1);
            (void)nbr_observe(&t, &b, 1000 + id, LINK_EST_UNCOUNTED);
        }
    assert_int_equal(t.evictions, 0);
    cp_beacon_t nb = beacon(999, 500);
    nbr_entry_t *e = nbr_observe(&t, &nb, 5000, LINK_EST_UNCOUNTED);
    assert_int_equal(t.evictions, 1);
    assert_int_equal(e->id, 999);
    assert_null(nbr_live(&t, 5, 5000, 1000000));   /* 5 was silent longest: gone */
    assert_non_null(nbr_live(&t, 4, 5000, 1000000));
    int expected, received;
    link_est_counts(&e->link, &expected, &received);  /* fresh evidence, not vehicle 5's */
    assert_int_equal(expected, 1);
    assert_int_equal(received, 1);
    assert_int_equal(e->link.first_seq, 500);
}

int main(void)
{
    cp_log_init("test", CP_LOG_ERROR);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_entry_per_vehicle),
        cmocka_unit_test(test_full_table_evicts_silent_longest),
    };
    return cmocka_run_group_tests_name("obu_neighbours", tests, NULL, NULL);
}
