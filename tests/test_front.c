/* test_front.c: the measures of a Pareto front (src/campaign/front.h) against values computed
 * by hand: the non-dominated filter, the exact hypervolume in 2-D (a staircase) and 3-D (boxes
 * by inclusion-exclusion), the spread (Deb's Delta: 0 for even gaps, 0.8 for gaps of 0.1 and
 * 0.9 of the range) and the knee (the point of least normalised sum, none on a straight
 * front). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>

#include "campaign/front.h"

#define TOL 1e-12

static void filter_keeps_the_non_dominated_and_the_first_of_equal_points(void **state)
{
    (void)state;
    const double p[] = {1, 3, 2, 2, 2.5, 2.5, 3, 1, 2, 2, 0.5, 4};
    int keep[6];
    assert_int_equal(sbi_front_filter(p, 6, 2, keep), 4);
    const int want[] = {1, 1, 0, 1, 0, 1}; /* (2.5, 2.5) dominated; the second (2, 2) a copy */
    for (int i = 0; i < 6; i++)
        assert_int_equal(keep[i], want[i]);
    const double q[] = {1, 1, 1, 0, 2, 2, 2, 0, 2, 2, 2, 0, 2, 2, 2};
    int k3[5];
    assert_int_equal(sbi_front_filter(q, 5, 3, k3), 4); /* (2, 2, 2) dominated by (1, 1, 1) */
    assert_int_equal(k3[4], 0);
}

static void hypervolume_2d_is_the_staircase_area(void **state)
{
    (void)state;
    /* (1,3), (2,2), (3,1) below (4,4): 1 x 1 + 1 x 2 + 1 x 3 = 6 */
    const double p[] = {3, 1, 1, 3, 2, 2};
    const double ref[] = {4, 4};
    assert_float_equal(sbi_front_hypervolume(p, 3, 2, ref), 6.0, TOL);
    /* a dominated point and one beyond the reference add nothing */
    const double q[] = {3, 1, 1, 3, 2, 2, 2.5, 2.5, 5, 0};
    assert_float_equal(sbi_front_hypervolume(q, 5, 2, ref), 6.0, TOL);
    assert_float_equal(sbi_front_hypervolume(p, 0, 2, ref), 0.0, 0);
    const double one[] = {1, 1};
    const double r2[] = {3, 2.5};
    assert_float_equal(sbi_front_hypervolume(one, 1, 2, r2), 3.0, TOL);
}

static void hypervolume_3d_is_the_union_of_the_boxes(void **state)
{
    (void)state;
    const double one[] = {1, 1, 1};
    const double r1[] = {2, 3, 4};
    assert_float_equal(sbi_front_hypervolume(one, 1, 3, r1), 6.0, TOL); /* 1 x 2 x 3 */
    /* (0,0,1), (0,1,0) below (1,2,2): 2 + 2 - 1 = 3 */
    const double two[] = {0, 0, 1, 0, 1, 0};
    const double r2[] = {1, 2, 2};
    assert_float_equal(sbi_front_hypervolume(two, 2, 3, r2), 3.0, TOL);
    /* the three unit points below (2,2,2): 3 x 4 - 3 x 2 + 1 = 7 */
    const double three[] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double r3[] = {2, 2, 2};
    assert_float_equal(sbi_front_hypervolume(three, 3, 3, r3), 7.0, TOL);
    /* with a dominated point and one beyond the reference: the same */
    const double more[] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1.5, 1.5, 1.5, 0, 0, 3};
    assert_float_equal(sbi_front_hypervolume(more, 5, 3, r3), 7.0, TOL);
}

static void spread_is_zero_for_even_gaps_and_deb_delta_otherwise(void **state)
{
    (void)state;
    const double even[] = {0, 1, 0.5, 0.5, 1, 0};
    assert_float_equal(sbi_front_spread(even, 3, 2), 0.0, TOL);
    /* gaps 0.1 sqrt 2 and 0.9 sqrt 2, mean 0.5 sqrt 2: (0.4 + 0.4) / (2 x 0.5) = 0.8; in
     * other units (normalised away) the same */
    const double uneven[] = {0, 10, 0.1, 9, 1, 0};
    assert_float_equal(sbi_front_spread(uneven, 3, 2), 0.8, 1e-12);
    /* 3-D: the three unit points, nearest neighbours all sqrt 2 apart */
    const double three[] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    assert_float_equal(sbi_front_spread(three, 3, 3), 0.0, TOL);
    /* 3-D, four points normalised to (0,0,0), (1/3,0,0), (0,1/3,0), (1,1,1): nearest
     * distances a = 1/3 (three times) and b = sqrt(22)/3; mean m = (3a + b)/4, deviations
     * 3(m - a) + (b - m) = 1.5 (b - a): Delta = 1.5 (b - a) / (4 m) = 1.5 (sqrt 22 - 1) /
     * (3 + sqrt 22) */
    const double four[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 3, 3, 3};
    assert_float_equal(sbi_front_spread(four, 4, 3), 1.5 * (sqrt(22) - 1) / (3 + sqrt(22)), 1e-12);
    const double single[] = {1, 2};
    assert_true(isnan(sbi_front_spread(single, 1, 2)));
}

static void knee_is_the_point_of_least_normalised_sum(void **state)
{
    (void)state;
    const double convex[] = {0, 1, 0.2, 0.3, 0.6, 0.1, 1, 0}; /* sums 1, 0.5, 0.7, 1 */
    assert_int_equal(sbi_front_knee(convex, 4, 2), 1);
    const double scaled[] = {0, 100, 2, 30, 6, 10, 10, 0}; /* the same front in other units */
    assert_int_equal(sbi_front_knee(scaled, 4, 2), 1);
    const double straight[] = {0, 1, 0.5, 0.5, 1, 0};
    assert_int_equal(sbi_front_knee(straight, 3, 2), -1);
    const double two[] = {0, 1, 1, 0};
    assert_int_equal(sbi_front_knee(two, 2, 2), -1);
    /* 3-D: the ends (1,0,0), (0,1,0), (0,0,1) sum 1; (0.2,0.2,0.2) sums 0.6 */
    const double p3[] = {1, 0, 0, 0, 1, 0, 0.2, 0.2, 0.2, 0, 0, 1};
    assert_int_equal(sbi_front_knee(p3, 4, 3), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(filter_keeps_the_non_dominated_and_the_first_of_equal_points),
        cmocka_unit_test(hypervolume_2d_is_the_staircase_area),
        cmocka_unit_test(hypervolume_3d_is_the_union_of_the_boxes),
        cmocka_unit_test(spread_is_zero_for_even_gaps_and_deb_delta_otherwise),
        cmocka_unit_test(knee_is_the_point_of_least_normalised_sum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
