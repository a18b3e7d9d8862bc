/*
 * Absurd-input reproducers: absurd_inputs.c, huge_w_scan.c, huge_w_trap.c. Observed on
 * ABI 0.1: 2-D nodes at 1e160 mm or more gave LRB_OK with Inf/NaN stiffness; u = 1e300
 * was reported as excess tension with a 301-digit number; w = 1e154 mm was accepted and
 * left a record no step could leave. Expected (and checked): the geometry refused naming
 * the node, deformations outside the documented range refused with the non-recoverable
 * LRB_ERR_OUT_OF_RANGE naming the input, short messages, and every success an
 * equilibrium that re-solves.
 */
#include <float.h>

#include "repro.h"

static lrb_geometry2d geometry_with_node_i(double x, double y) {
    lrb_geometry2d g;
    memset(&g, 0, sizeof g);
    g.node_i[0] = x;
    g.node_i[1] = y;
    g.node_j[1] = 117;
    g.shear_distance = 0.5;
    g.rotational_stiffness = -1;
    return g;
}

/* absurd_inputs.c (a), (a'), (b): far nodes are refused, never OK with a non-finite
 * stiffness. */
static void far_nodes(repro_log *l, lrb_params *p) {
    size_t n = 0;
    double *s0, *s1, f[6], k[36], ug[6] = {0, 0, 0, 0, 0, 0}, x;
    int c, bad = 0;
    static const double xi[2][2] = {{-1e300, 0}, {0, DBL_MAX}};
    lrb_element2d_state_len(p, &n);
    s0 = (double *)calloc(n, sizeof(double));
    s1 = (double *)calloc(n, sizeof(double));
    lrb_element2d_state_init(p, s0, n);
    for (c = 0; c < 2; c++) {
        lrb_geometry2d g = geometry_with_node_i(xi[c][0], xi[c][1]);
        lrb_step_report r;
        lrb_element *e = NULL;
        lrb_status rc;
        r.dt_scale = 1;
        rc = lrb_integrate_2d(p, &g, s0, s1, n, ug, 0.0, LRB_TANGENT_CONSISTENT, f, k, &r);
        repro_check(l, rc == LRB_ERR_INVALID_ARGUMENT && strstr(repro_message(), "geometry.node_i"),
                    "absurd_inputs (a) node_i = (%g, %g): integrate_2d refused naming node_i (%s)",
                    g.node_i[0], g.node_i[1], lrb_status_name(rc));
        rc = lrb_element_new_2d(p, &g, &e);
        repro_check(l, rc == LRB_ERR_INVALID_ARGUMENT && e == NULL,
                    "absurd_inputs (b) node_i = (%g, %g): element_new_2d refused (%s)",
                    g.node_i[0], g.node_i[1], lrb_status_name(rc));
        lrb_element_free(e);
    }
    for (x = 1e10; x <= 1e300; x *= 1e10) {
        lrb_geometry2d g = geometry_with_node_i(-x, 0);
        lrb_step_report r;
        r.dt_scale = 1;
        if (lrb_integrate_2d(p, &g, s0, s1, n, ug, 0.0, LRB_TANGENT_CONSISTENT, f, k, &r) == LRB_OK &&
            !(repro_finite(k, 36) && repro_finite(f, 6))) {
            bad++;
        }
    }
    repro_check(l, bad == 0, "absurd_inputs (a') node_i.x = -1e10 .. -1e300: %d OK with non-finite output", bad);
    free(s0);
    free(s1);
}

/* absurd_inputs.c (c), (d), (e): u = 1e300, w = 1e154, dt = -1e300. */
static void absurd_deformations(repro_log *l, lrb_params *p) {
    size_t n = repro_state_len(p);
    double *s0 = (double *)calloc(n, sizeof(double)), *s1 = (double *)calloc(n, sizeof(double));
    double f[3], k[6], d[2] = {1, 1};
    lrb_step_report r;
    lrb_status rc;
    lrb_state_init(p, s0, n);
    rc = repro_step(p, s0, s1, n, 1e300, 1.0, f, k, &r);
    repro_check(l, rc == LRB_ERR_OUT_OF_RANGE && !lrb_status_is_recoverable(rc) &&
                       strstr(repro_message(), "u = 1e300") && repro_message_clean(300),
                "absurd_inputs (c) u = 1e300: OUT_OF_RANGE, not recoverable, short message naming u "
                "(%s: %s)", lrb_status_name(rc), repro_message());
    rc = repro_step(p, s0, s1, n, 0, 1e154, f, k, &r);
    repro_check(l, rc == LRB_ERR_OUT_OF_RANGE && strstr(repro_message(), "w = 1e154"),
                "absurd_inputs (d) w = 1e154: OUT_OF_RANGE naming w (%s)", lrb_status_name(rc));
    r.dt_scale = 1;
    rc = lrb_integrate(p, s0, s1, n, d, -1e300, LRB_TANGENT_CONSISTENT, f, k, &r);
    repro_check(l, rc == LRB_ERR_INVALID_ARGUMENT && repro_message_clean(120),
                "absurd_inputs (e) dt = -1e300: INVALID_ARGUMENT with a message of %zu bytes: %s",
                strlen(repro_message()), repro_message());
    free(s0);
    free(s1);
}

/* huge_w_scan.c: a first step to w = W, then an ordinary step and its re-solve. Every W
 * past Tr (60 mm) is refused: beyond Tr + |u| (67.4 mm) as an input, below it because the
 * rubber would shorten by more than its thickness (eps0 < -1); every success re-solves. */
static void huge_w_scan(repro_log *l, lrb_params *p) {
    static const double W[] = {1, 10, 60, 67.35, 67.36, 100, 1e3, 1e4, 1e6, 1e10, 1e20, 1e50, 1e100, 1e154, 1e200, 1e300};
    size_t n = repro_state_len(p), i;
    double *s0 = (double *)calloc(n, sizeof(double)), *s1 = (double *)calloc(n, sizeof(double));
    for (i = 0; i < sizeof W / sizeof W[0]; i++) {
        double f[3], k[6], dev1 = 0, dev2 = 0;
        lrb_step_report r;
        lrb_status a, b = LRB_OK;
        lrb_state_init(p, s0, n);
        a = repro_step(p, s0, s1, n, 7.3573938535396586, W[i], f, k, &r);
        if (a == LRB_OK) {
            dev1 = repro_resolve(p, s1, n, 7.3573938535396586, W[i]);
            memcpy(s0, s1, n * sizeof(double));
            b = repro_step(p, s0, s1, n, 7.7686288639214123, -0.76908799677204498, f, k, &r);
            if (b == LRB_OK) {
                dev2 = repro_resolve(p, s1, n, 7.7686288639214123, -0.76908799677204498);
            }
        }
        /* Within the range a step may fail to converge (recoverable), but every success
         * must re-solve to itself. */
        repro_check(l, W[i] > 60 ? a == LRB_ERR_OUT_OF_RANGE
                                 : ((a == LRB_OK || lrb_status_is_recoverable(a)) &&
                                    (b == LRB_OK || lrb_status_is_recoverable(b)) &&
                                    dev1 <= REPRO_FIXED_POINT_TOL && dev2 <= REPRO_FIXED_POINT_TOL),
                    "huge_w_scan w1 = %g: step 1 %s, step 2 %s, re-solve deviations %.2e %.2e", W[i],
                    lrb_status_name(a), lrb_status_name(b), dev1, dev2);
    }
    free(s0);
    free(s1);
}

/* huge_w_trap.c: fuzz case 108376. Step 1 (w = 1.15e154 mm) is refused and leaves the
 * committed record alone; the ordinary step 2 from the virgin state is an equilibrium
 * and small steps from it converge. */
static void huge_w_trap(repro_log *l, lrb_params *p) {
    size_t n = repro_state_len(p);
    double *s0 = (double *)calloc(n, sizeof(double)), *s1 = (double *)calloc(n, sizeof(double));
    double *v = (double *)calloc(n, sizeof(double)), f[3], k[6], dev;
    const double u2 = 7.7686288639214123, w2 = -0.76908799677204498;
    int fails = 0, steps = 0, dir;
    lrb_step_report r;
    lrb_status rc;
    lrb_state_init(p, s0, n);
    memcpy(v, s0, n * sizeof(double));
    rc = repro_step(p, s0, s1, n, 0x1.d6df8a782fa1cp+2, 0x1.7dddf6b095ff1p+511, f, k, &r);
    repro_check(l, rc == LRB_ERR_OUT_OF_RANGE && !lrb_status_is_recoverable(rc) &&
                       memcmp(s0, v, n * sizeof(double)) == 0,
                "huge_w_trap step 1 (w = 1.15e154): %s, not recoverable, state0 untouched",
                lrb_status_name(rc));
    rc = repro_step(p, s0, s1, n, u2, w2, f, k, &r);
    dev = rc == LRB_OK ? repro_resolve(p, s1, n, u2, w2) : INFINITY;
    repro_check(l, rc == LRB_OK && repro_finite(f, 3) && dev <= REPRO_FIXED_POINT_TOL,
                "huge_w_trap step 2 from the virgin state: %s, re-solve deviation %.2e",
                lrb_status_name(rc), dev);
    if (rc == LRB_OK) {
        double h;
        memcpy(s0, s1, n * sizeof(double));
        for (dir = 0; dir < 8; dir++) {
            for (h = 1e-9; h <= 1.0001; h *= 1000) {
                double a = dir * 0.78539816339744831;
                fails += repro_step(p, s0, s1, n, u2 + h * cos(a), w2 + h * sin(a), f, k, &r) != LRB_OK;
                steps++;
            }
        }
    }
    repro_check(l, steps == 32 && fails == 0,
                "huge_w_trap: %d of %d small steps (1e-9..1 mm, 8 directions) fail", fails, steps);
    free(s0);
    free(s1);
    free(v);
}

int repro_absurd_inputs(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    far_nodes(&l, p);
    absurd_deformations(&l, p);
    lrb_params_free(p);
    return l.failures;
}

int repro_huge_w_scan(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    huge_w_scan(&l, p);
    lrb_params_free(p);
    return l.failures;
}

int repro_huge_w_trap(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    huge_w_trap(&l, p);
    lrb_params_free(p);
    return l.failures;
}
