/*
 * Shared helpers of the reliability reproducers (the C files of tests/c/repro/): ports, to the ABI
 * 0.2 header, of the C programs of the issue-11 campaign. Each file exports one
 * `int repro_<name>(char *log, size_t len)` returning its number of failed checks;
 * tests/tests/reliability_repro.rs runs them.
 */
#ifndef LRB_REPRO_H
#define LRB_REPRO_H

#include "lrb.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Tolerance of the fixed-point check, as FIXED_POINT_TOLERANCE of the Rust kernel. */
#define REPRO_FIXED_POINT_TOL 2e-3

typedef struct {
    char *buf;
    size_t len;
    size_t used;
    int failures;
} repro_log;

static inline void repro_say(repro_log *l, const char *fmt, ...) {
    va_list ap;
    int n;
    if (l->buf == NULL || l->used + 1 >= l->len) {
        return;
    }
    va_start(ap, fmt);
    n = vsnprintf(l->buf + l->used, l->len - l->used, fmt, ap);
    va_end(ap);
    if (n > 0) {
        l->used += (size_t)n;
        if (l->used >= l->len) {
            l->used = l->len - 1;
        }
    }
}

/* Records one check: `ok`, and a line saying what was checked. */
static inline void repro_check(repro_log *l, int ok, const char *fmt, ...) {
    char what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (!ok) {
        l->failures++;
    }
    repro_say(l, "%s %s\n", ok ? "ok  " : "FAIL", what);
}

static inline repro_log repro_open(char *buf, size_t len) {
    repro_log l;
    l.buf = buf;
    l.len = len;
    l.used = 0;
    l.failures = 0;
    if (buf != NULL && len > 0) {
        buf[0] = 0;
    }
    return l;
}

/* The thread's last message (empty if none). */
static inline const char *repro_message(void) {
    static char m[2048];
    m[0] = 0;
    lrb_last_error_message(m, sizeof m);
    return m;
}

/* The message is a clean C string: its length is the one returned, no control
 * character, at most `max` bytes. */
static inline int repro_message_clean(size_t max) {
    char m[4096];
    size_t n = lrb_last_error_message(m, sizeof m), i;
    if (n >= sizeof m || strlen(m) != n || n > max) {
        return 0;
    }
    for (i = 0; i < n; i++) {
        if ((unsigned char)m[i] < 0x20 || m[i] == 0x7f) {
            return 0;
        }
    }
    return 1;
}

static inline lrb_params *repro_thesis(void) {
    lrb_params *p = NULL;
    lrb_params_preset("thesis-lrb", &p);
    return p;
}

static inline size_t repro_state_len(const lrb_params *p) {
    size_t n = 0;
    lrb_state_len(p, &n);
    return n;
}

static inline int repro_finite(const double *a, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) {
        if (!isfinite(a[i])) {
            return 0;
        }
    }
    return 1;
}

/* One basic kernel step (consistent tangent) from `s0` to `s1`. */
static inline lrb_status repro_step(const lrb_params *p, const double *s0, double *s1, size_t n, double u,
                             double w, double *f, double *k, lrb_step_report *r) {
    double d[2];
    d[0] = u;
    d[1] = w;
    r->dt_scale = 1.0;
    return lrb_integrate(p, s0, s1, n, d, 0.0, LRB_TANGENT_CONSISTENT, f, k, r);
}

/* The record deviation of the Rust kernel (`record_deviation`): the largest entrywise
 * difference relative to the larger entry, floored at `abs_floor` and at 1e-6 of the
 * largest entry. */
static inline double repro_deviation(const double *a, const double *b, size_t n, double abs_floor) {
    double big = 0, floor_, worst = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        big = fmax(big, fmax(fabs(a[i]), fabs(b[i])));
    }
    floor_ = fmax(fmax(1e-6 * big, abs_floor), 2.2250738585072014e-308);
    for (i = 0; i < n; i++) {
        double d = fabs(a[i] - b[i]) / fmax(fmax(fabs(a[i]), fabs(b[i])), floor_);
        if (d != d) {
            return INFINITY;
        }
        worst = fmax(worst, d);
    }
    return worst;
}

/* The deviation of two 2-D bearing records of `p` over their state (`state_deviation`
 * of the Rust kernel): entries 0-8 (u, w, the 7 unknowns) and 23.. (eps_max_peak, the
 * memory); not the sensitivities 9-22, the step's algorithmic tangent, which depends on
 * the increment (the lead core's backward-Euler step). Absolute floor: 1e-12 of the
 * bearing's scale max(H, G0 Ab/Tr H, 1). */
static inline double repro_state_deviation(const lrb_params *p, const double *a, const double *b, size_t n) {
    lrb_bearing_info bi;
    double *x = (double *)calloc(n, sizeof(double)), *y = (double *)calloc(n, sizeof(double)), d;
    size_t i, m = 0;
    for (i = 0; i < n; i++) {
        if (i < 9 || i >= 23) {
            x[m] = a[i];
            y[m] = b[i];
            m++;
        }
    }
    lrb_params_info(p, &bi);
    d = repro_deviation(x, y, m, 1e-12 * fmax(fmax(bi.height, bi.shear_stiffness * bi.height), 1.0));
    free(x);
    free(y);
    return d;
}

/* The fixed-point property of a success: `s1`, solved at (u, w), re-solved at (u, w)
 * succeeds and gives a record whose state is within REPRO_FIXED_POINT_TOL of it. Returns
 * the deviation (INFINITY if the re-solve fails). */
static inline double repro_resolve(const lrb_params *p, const double *s1, size_t n, double u, double w) {
    double *s2 = (double *)calloc(n, sizeof(double)), f[3], k[6], dev = INFINITY;
    lrb_step_report r;
    if (repro_step(p, s1, s2, n, u, w, f, k, &r) == LRB_OK) {
        dev = repro_state_deviation(p, s1, s2, n);
    }
    free(s2);
    return dev;
}

#endif
