/* test_core_envelope.c - the fixed-point formats carry every input the
 * core accepts: each input driven to the edge of its accepted range, the
 * fixed build against the double build, and a saturation flagged whenever
 * one happens.
 *
 *  - The heat flows.  The oil's heat balance (core/cd_damper_impl.h,
 *    heat_balance) sums the film's power, the convection to the air and
 *    the conduction to the crank nose in the power format; with the ring
 *    locked (viscosity x 1e6) or free (x 1e-30) the film's power is ~0, and
 *    the balance is the two heat paths alone, at their largest when the oil
 *    starts at the table's highest temperature and the air and the nose
 *    are at its lowest.  The lumped heat capacity is scaled down so that
 *    the oil cools through most of its range in 0.5 s of simulated time.
 *    The double build's cooling is checked against the closed form of the
 *    first-order balance, C dT/dt = -(hA + G) (T - T_sink) with the two
 *    sinks at the same temperature; the fixed build against the double
 *    one.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "crankdamp.h"
#include "support_core.h"

#define ENV_STEPS 10000 /* 0.5 s at the reference's 50 us */

typedef struct {
    double temp[ENV_STEPS / 1000]; /* the oil every 1000 steps */
    unsigned flags;                /* OR over the run */
} env_run;

/* The oil of the core of type on g from temp_max, the air and the nose at
 * temp_min, 1500 rpm full load. */
static int cooling_run(const cd_gen *g, cd_host_type type, env_run *r)
{
    cd_host_model *hm;
    cd_host_input in;
    cd_host_output out;
    cd_err err;
    int s;
    hm = cli_host_create(g, type, g->temp_max_degc, &err);
    if (hm == NULL) {
        print_message("  %s build refuses the tables: %s\n", cd_host_type_name(type), err.msg);
        return -1;
    }
    sc_input(g, 1500.0, 1.0, &in);
    in.air_temp_degc = g->temp_min_degc;
    in.engine_temp_degc = g->temp_min_degc;
    r->flags = 0u;
    for (s = 0; s < ENV_STEPS; ++s) {
        cd_host_step(hm, &in, &out);
        r->flags |= out.flags;
        if ((s + 1) % 1000 == 0) {
            r->temp[s / 1000] = out.oil_temp_degc;
        }
    }
    cd_host_destroy(hm);
    return 0;
}

static void heat_flows(double factor)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    cd_gen *g;
    env_run d, q;
    double tau_s, hA_w_per_k;
    int k, fails = 0;
    sc_scale_oil(e, factor);
    e->damper.heat_capacity_j_per_k *= 1e-3;
    g = sc_build_gen(e, -1.0, NULL);
    assert_int_equal(cooling_run(g, CD_HOST_F64, &d), 0);
    assert_int_equal(cooling_run(g, CD_HOST_Q31, &q), 0);
    /* the double build against the closed form: hA at 1500 rpm from the
     * table (linear in rpm between its points), G, C */
    {
        double x = (1500.0 - g->conv_rpm0) / g->conv_step_rpm;
        int i = (int)floor(x);
        hA_w_per_k = g->conv_w_per_k[i] + (x - i) * (g->conv_w_per_k[i + 1] - g->conv_w_per_k[i]);
    }
    tau_s = e->damper.heat_capacity_j_per_k / (hA_w_per_k + g->engine_conductance_w_per_k);
    for (k = 0; k < ENV_STEPS / 1000; ++k) {
        double t_s = (double)(k + 1) * 1000.0 * g->ssm.step_s;
        double exact = g->temp_min_degc + (g->temp_max_degc - g->temp_min_degc) * exp(-t_s / tau_s);
        int ok_d = fabs(d.temp[k] - exact) <= 0.01 * (g->temp_max_degc - exact) + 0.05;
        int ok_q = fabs(q.temp[k] - d.temp[k]) <= 0.05;
        print_message("viscosity x %g, %.2f s: oil double %.3f degC (closed form %.3f), fixed %.3f%s\n",
                      factor, t_s, d.temp[k], exact, q.temp[k], ok_d && ok_q ? "" : "  WRONG");
        fails += !ok_d + !ok_q;
    }
    /* no saturation happened, and none is flagged */
    print_message("  fixed build flags 0x%x\n", q.flags);
    assert_int_equal(q.flags & CD_FLAG_SATURATED, 0);
    assert_int_equal(fails, 0);
    free(g);
    free(e);
}

static void test_heat_flows_locked_ring(void **state)
{
    (void)state;
    heat_flows(1e6);
}

static void test_heat_flows_free_ring(void **state)
{
    (void)state;
    heat_flows(1e-30);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heat_flows_locked_ring),
        cmocka_unit_test(test_heat_flows_free_ring),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
