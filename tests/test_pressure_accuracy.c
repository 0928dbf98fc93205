/* test_pressure_accuracy.c - the cylinder pressure of the single-zone model
 * (tools/physics/excitation_pressure.c), however it integrates the closed
 * cycle, against a reference integration written here.
 *
 * The reference is the same first law written out from the textbook
 * (Heywood, Internal Combustion Engine Fundamentals 1988, eq. 9.25 with the
 * polytropic exponent for the ratio of specific heats; Wiebe rate from
 * x_b = 1 - exp(-a y^(m+1)), eq. 9.28; crank-slider volume from
 * x = r (1 - cos th) + l (1 - sqrt(1 - lambda^2 sin^2 th))), integrated by
 * classical RK4 at 0.0025 deg over the whole closed cycle (IVC at -180 deg
 * to EVO at 180 deg; the burn starts lie on its grid), whose error is far
 * below the tolerance; and the gas exchange written out from the
 * description in excitation.h (halving the reference's step changes the
 * errors below in their third digit).  Checked: every pressure of the
 * 1-deg grid within 3e-9 of the peak pressure, and the gas-torque orders
 * 0.5..24 of the whole cycle (phasors and mean) within 2e-9 of the
 * largest order.  (RK4 at a fixed 0.05 deg over the whole closed cycle,
 * the model's method before it took the exact motored compression and a
 * longer step after the burns, is off by at most 1.9e-9 and 0.91e-9 here;
 * the orders of RK4 at 0.5 deg throughout, by 8.3e-7.)  For the
 * Ruby 7.0 reference's pressure description (tables/ruby70.ini: burns of
 * 10 and 55 deg from -5 and -1 deg) at full, part and zero heat, at full
 * and part boost.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "excitation.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define N_ANG 720
#define N_ORD 48
#define REF_STEPS_PER_DEG 400

/* One cylinder with the pressure description of tables/ruby70.ini. */
static cd_engine *make_engine(void)
{
    cd_engine *e = calloc(1, sizeof *e);
    assert_non_null(e);
    strcpy(e->name, "test one");
    strcpy(e->path, "test.ini");
    e->n_cyl = 1;
    e->bore_m = 0.110;
    e->stroke_m = 0.125;
    e->crank_radius_m = 0.0625;
    e->conrod_m = 0.225;
    e->reciprocating_mass_kg = 2.0;
    e->firing_order[0] = 1;
    e->firing_angle_deg[0] = 0.0;
    e->speed_min_rpm = 600.0;
    e->speed_max_rpm = 2300.0;
    e->mech_efficiency = 0.9;
    e->max_order = 24.0;
    e->pressure.model = CD_PRESSURE_WIEBE;
    e->pressure.compression_ratio = 17.3;
    e->pressure.polytropic_exponent = 1.35;
    e->pressure.intake_pressure_pa = 2.7e5;
    e->pressure.exhaust_pressure_pa = 2.5e5;
    e->pressure.n_wiebe = 2;
    e->pressure.wiebe_start_deg[0] = -5.0;
    e->pressure.wiebe_start_deg[1] = -1.0;
    e->pressure.wiebe_duration_deg[0] = 10.0;
    e->pressure.wiebe_duration_deg[1] = 55.0;
    e->pressure.wiebe_shape_m[0] = 2.0;
    e->pressure.wiebe_shape_m[1] = 1.2;
    e->pressure.wiebe_efficiency_a[0] = 6.908;
    e->pressure.wiebe_efficiency_a[1] = 6.908;
    e->pressure.wiebe_fraction[0] = 0.10;
    e->pressure.wiebe_fraction[1] = 0.90;
    e->pressure.heat_per_cycle_j = 4420.0;
    return e;
}

/* Volume (m^3) and dV/dth (m^3/rad) at th (rad), written out. */
static void ref_volume(const cd_engine *e, double th, double *v, double *dv)
{
    double r = e->crank_radius_m, l = e->conrod_m, lam = r / l;
    double area = 0.25 * PI * e->bore_m * e->bore_m;
    double s = sin(th), root = sqrt(1.0 - lam * lam * s * s);
    *v = area * 2.0 * r / (e->pressure.compression_ratio - 1.0) +
         area * (r * (1.0 - cos(th)) + l * (1.0 - root));
    *dv = area * r * (s + lam * sin(2.0 * th) / (2.0 * root));
}

/* dQ/dth (J/rad) at th (rad): the Wiebe functions' rates times the heat. */
static double ref_heat_rate(const cd_pressure *pr, double heat_j, double th)
{
    double rate = 0.0, th_deg = th / DEG;
    int j;
    for (j = 0; j < pr->n_wiebe; ++j) {
        double y = (th_deg - pr->wiebe_start_deg[j]) / pr->wiebe_duration_deg[j];
        double a = pr->wiebe_efficiency_a[j], m = pr->wiebe_shape_m[j];
        if (y >= 0.0) {
            rate += pr->wiebe_fraction[j] * a * (m + 1.0) * pow(y, m) *
                    exp(-a * pow(y, m + 1.0)) / (pr->wiebe_duration_deg[j] * DEG);
        }
    }
    return heat_j * rate;
}

static double ref_rhs(const cd_engine *e, double heat_j, double th, double p)
{
    double v, dv, n = e->pressure.polytropic_exponent;
    ref_volume(e, th, &v, &dv);
    return ((n - 1.0) * ref_heat_rate(&e->pressure, heat_j, th) - n * p * dv) / v;
}

static double blend_down(double u)
{
    return u <= 0.0 ? 1.0 : u >= 1.0 ? 0.0 : 0.5 * (1.0 + cos(PI * u));
}

/* The reference pressure on the 1-deg grid of the cycle (0 = firing TDC). */
static void ref_cycle(const cd_engine *e, double gas_load, double heat_load, double *p_pa)
{
    const cd_pressure *pr = &e->pressure;
    const double h = DEG / REF_STEPS_PER_DEG, amb = 1.0e5;
    double p_in = amb + gas_load * (pr->intake_pressure_pa - amb);
    double p_ex = amb + gas_load * (pr->exhaust_pressure_pa - amb);
    double q = heat_load * pr->heat_per_cycle_j, p = p_in, p_evo;
    int k, i;
    p_pa[540] = p_in;
    for (k = 0; k < 360 * REF_STEPS_PER_DEG; ++k) {
        double t = -PI + h * (double)k;
        double k1 = ref_rhs(e, q, t, p);
        double k2 = ref_rhs(e, q, t + 0.5 * h, p + 0.5 * h * k1);
        double k3 = ref_rhs(e, q, t + 0.5 * h, p + 0.5 * h * k2);
        double k4 = ref_rhs(e, q, t + h, p + h * k3);
        p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if ((k + 1) % REF_STEPS_PER_DEG == 0) {
            int deg = (k + 1) / REF_STEPS_PER_DEG - 180; /* -179..180 */
            p_pa[deg < 0 ? deg + 720 : deg] = p;
        }
    }
    p_evo = p_pa[180];
    for (i = 181; i < 540; ++i) {
        double a = (double)i;
        if (a < 210.0) {
            p_pa[i] = p_ex + (p_evo - p_ex) * blend_down((a - 180.0) / 30.0);
        } else if (a <= 345.0) {
            p_pa[i] = p_ex;
        } else {
            p_pa[i] = p_in + (p_ex - p_in) * blend_down((a - 345.0) / 30.0);
        }
    }
}

/* Largest |difference| of the two cycles' gas-torque orders (as phasors)
 * and of their means, and the largest order. */
static void order_error(const cd_engine *e, const double *p_got, const double *p_ref,
                        double *diff, double *big)
{
    double t_got[N_ANG], t_ref[N_ANG], a_got[N_ORD], a_ref[N_ORD], f_got[N_ORD], f_ref[N_ORD];
    double m_got, m_ref;
    int i, k;
    for (i = 0; i < N_ANG; ++i) {
        t_got[i] = excitation_gas_torque_nm(e, (double)i * DEG, p_got[i] - 1.0e5);
        t_ref[i] = excitation_gas_torque_nm(e, (double)i * DEG, p_ref[i] - 1.0e5);
    }
    excitation_harmonics(N_ANG, t_got, N_ORD, &m_got, a_got, f_got);
    excitation_harmonics(N_ANG, t_ref, N_ORD, &m_ref, a_ref, f_ref);
    *diff = fabs(m_got - m_ref);
    *big = fabs(m_ref);
    for (k = 0; k < N_ORD; ++k) {
        double re = a_got[k] * cos(f_got[k]) - a_ref[k] * cos(f_ref[k]);
        double im = a_got[k] * sin(f_got[k]) - a_ref[k] * sin(f_ref[k]);
        *diff = fmax(*diff, hypot(re, im));
        *big = fmax(*big, a_ref[k]);
    }
}

static void check_point(const cd_engine *e, double gas_load, double heat_load)
{
    double ang[N_ANG], p[N_ANG], ref[N_ANG], peak = 0.0, worst = 0.0, d_ord, big_ord;
    cd_err err;
    int i;
    memset(&err, 0, sizeof err);
    for (i = 0; i < N_ANG; ++i) {
        ang[i] = (double)i;
    }
    assert_int_equal(excitation_pressure_at(e, gas_load, heat_load, N_ANG, ang, p, &err), 0);
    ref_cycle(e, gas_load, heat_load, ref);
    for (i = 0; i < N_ANG; ++i) {
        peak = fmax(peak, ref[i]);
        worst = fmax(worst, fabs(p[i] - ref[i]));
    }
    order_error(e, p, ref, &d_ord, &big_ord);
    print_message("gas %.2f heat %.2f: pressure off by %.2e of the peak %.4g Pa, "
                  "orders by %.2e of the largest %.4g N m\n",
                  gas_load, heat_load, worst / peak, peak, d_ord / big_ord, big_ord);
    assert_true(worst <= 3e-9 * peak);
    assert_true(d_ord <= 2e-9 * big_ord);
}

static void test_fired_full(void **state)
{
    cd_engine *e = make_engine();
    (void)state;
    check_point(e, 1.0, 1.0);
    check_point(e, 1.0, 0.7777);
    free(e);
}

static void test_fired_part(void **state)
{
    cd_engine *e = make_engine();
    (void)state;
    check_point(e, 0.3141, 0.2718);
    check_point(e, 0.0, 1.0);
    free(e);
}

static void test_motored(void **state)
{
    cd_engine *e = make_engine();
    (void)state;
    check_point(e, 1.0, 0.0);
    check_point(e, 0.0, 0.0);
    free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fired_full),
        cmocka_unit_test(test_fired_part),
        cmocka_unit_test(test_motored),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
