/*
 * Tension and idempotence reproducers: tension_code.c, resolve_grid.c and the two
 * records record_97742.txt, record_28974.txt (tests/data/repro/).
 * tension_code: pulling thesis-lrb in deformation control to w = -5 mm now succeeds
 * without a step cut at u = 0, 10 and 76 mm, P levelling off at the cavitation capacity
 * -56.5 kN with limits Tension|Cavitation; u = 1e300 is refused with the
 * non-recoverable LRB_ERR_OUT_OF_RANGE (it was NO_CONVERGENCE, "cut the step", forever).
 * resolve_grid and the records: every record returned with success re-solves at its own
 * input to itself (within REPRO_FIXED_POINT_TOL) and a small step from it converges. An
 * ABI 0.1 record (23 values) cannot be loaded, so the element is driven from the virgin
 * state to the record's committed deformation (entries 0, 1) and then to its target.
 */
#include "repro.h"

/* Host-style deformation control: steps of 0.01 mm down to w = -5 mm at lateral u,
 * halving on failure. */
static void pull(repro_log *l, lrb_params *p, double u, double tol) {
    size_t n = repro_state_len(p);
    double *s0 = (double *)calloc(n, sizeof(double)), *s1 = (double *)calloc(n, sizeof(double));
    double w = 0, dw = 0.01, f[3] = {0, 0, 0}, k[6];
    int cuts = 0;
    lrb_step_report r;
    lrb_state_init(p, s0, n);
    memset(&r, 0, sizeof r);
    while (w > -5.0 + 1e-9 && dw > 1e-9) {
        if (repro_step(p, s0, s1, n, u, w - dw, f, k, &r) == LRB_OK) {
            memcpy(s0, s1, n * sizeof(double));
            w -= dw;
        } else {
            dw *= 0.5;
            cuts++;
        }
    }
    repro_check(l, cuts == 0 && w <= -5.0 + 1e-9 && f[1] >= -56.5 * 1.001 && fabs(f[1] + 56.5) < tol * 56.5 &&
                       (r.limits & (LRB_LIMIT_TENSION | LRB_LIMIT_CAVITATION)) ==
                           (LRB_LIMIT_TENSION | LRB_LIMIT_CAVITATION),
                "tension_code u = %g: reached w = %.4f mm with %d cuts, P = %.3f kN (capacity "
                "-56.5 kN, within %g %%), limits %u", u, w, cuts, f[1], 100 * tol, r.limits);
    free(s0);
    free(s1);
}

static void tension_code(repro_log *l) {
    lrb_params *p = repro_thesis();
    size_t n = repro_state_len(p);
    double *s0 = (double *)calloc(n, sizeof(double)), *s1 = (double *)calloc(n, sizeof(double));
    double f[3], k[6];
    lrb_step_report r;
    lrb_status rc;
    /* At u = 0 and 10 mm P is on the plateau (-56.502 kN measured); at u = 76 mm the
     * tilted section has not reached it at w = -5 mm (-50.31 kN measured): never past
     * the capacity, within 12 %. */
    pull(l, p, 0.0, 0.002);
    pull(l, p, 10.0, 0.002);
    pull(l, p, 76.0, 0.12);
    lrb_state_init(p, s0, n);
    rc = repro_step(p, s0, s1, n, 1e300, -0.01, f, k, &r);
    repro_check(l, rc == LRB_ERR_OUT_OF_RANGE && !lrb_status_is_recoverable(rc) &&
                       strstr(repro_message(), "u = 1e300"),
                "tension_code u = 1e300: %s, not recoverable, names u: %s", lrb_status_name(rc),
                repro_message());
    free(s0);
    free(s1);
    lrb_params_free(p);
}

/* resolve_grid.c: a (u, w) grid from the virgin state for several a_t. */
static void resolve_grid(repro_log *l) {
    static const double ats[] = {0, 0.05, 0.5, 1.0};
    lrb_params *base = repro_thesis();
    double v[18];
    size_t a;
    lrb_params_to_values(base, v, 18);
    for (a = 0; a < 4; a++) {
        lrb_params *p = NULL;
        size_t n;
        double *s0, *s1, u, w, worst = 0;
        int ok = 0, bad = 0, pts = 0;
        v[10] = ats[a];
        if (lrb_params_from_values(v, 18, &p) != LRB_OK) {
            repro_check(l, 0, "resolve_grid a_t = %g: parameters refused", ats[a]);
            continue;
        }
        n = repro_state_len(p);
        s0 = (double *)calloc(n, sizeof(double));
        s1 = (double *)calloc(n, sizeof(double));
        lrb_state_init(p, s0, n);
        for (u = -400; u <= 400; u += 40) {
            for (w = -60; w <= 5; w += 2.5) {
                double f[3], k[6], dev;
                lrb_step_report r;
                pts++;
                if (repro_step(p, s0, s1, n, u, w, f, k, &r) != LRB_OK) {
                    continue;
                }
                ok++;
                dev = repro_resolve(p, s1, n, u, w);
                worst = fmax(worst, dev);
                bad += !(dev <= REPRO_FIXED_POINT_TOL) || !repro_finite(f, 3);
            }
        }
        repro_check(l, bad == 0 && ok > 0,
                    "resolve_grid a_t = %g: %d points, %d solved, %d do not re-solve to themselves "
                    "(largest deviation %.2e)", ats[a], pts, ok, bad, worst);
        free(s0);
        free(s1);
        lrb_params_free(p);
    }
    lrb_params_free(base);
}

/* Reads `key=` hex floats (comma separated) from a record line into `out`. */
static int read_list(const char *line, const char *key, double *out, int max) {
    const char *s = strstr(line, key);
    int i = 0;
    if (s == NULL) {
        return 0;
    }
    s += strlen(key);
    while (i < max) {
        char *end;
        out[i++] = strtod(s, &end);
        if (*end != ',') {
            break;
        }
        s = end + 1;
    }
    return i;
}

/* Ramps the committed deformation from `(u0, w0)` to `(u, w)` in `steps` steps, halving a
 * step that fails; returns LRB_OK if it got there. */
static lrb_status ramp(const lrb_params *p, double *s0, double *s1, size_t n, double u0, double w0,
                       double u, double w, int steps) {
    double t = 0, dt = 1.0 / steps, f[3], k[6];
    lrb_step_report r;
    while (t < 1.0 - 1e-12) {
        double t1 = fmin(1.0, t + dt);
        lrb_status rc = repro_step(p, s0, s1, n, u0 + t1 * (u - u0), w0 + t1 * (w - w0), f, k, &r);
        if (rc == LRB_OK) {
            memcpy(s0, s1, n * sizeof(double));
            t = t1;
        } else if (lrb_status_is_recoverable(rc) && dt > 1e-6) {
            dt *= 0.5;
        } else {
            return rc;
        }
    }
    return LRB_OK;
}

static void record(repro_log *l, const char *path) {
    char line[8192];
    double v[18], st[23], target[2];
    FILE *fp = fopen(path, "r");
    lrb_params *p = NULL;
    if (fp == NULL || fgets(line, sizeof line, fp) == NULL) {
        repro_check(l, 0, "%s: cannot read", path);
        if (fp) fclose(fp);
        return;
    }
    fclose(fp);
    if (read_list(line, "params=", v, 18) != 18 || read_list(line, "state=", st, 23) != 23 ||
        read_list(line, "target=", target, 2) != 2 || lrb_params_from_values(v, 18, &p) != LRB_OK) {
        repro_check(l, 0, "%s: unreadable record or parameters refused: %s", path, repro_message());
        return;
    }
    {
        size_t n = repro_state_len(p);
        double *s0 = (double *)calloc(n, sizeof(double)), *s1 = (double *)calloc(n, sizeof(double));
        double f[3], k[6], dev = INFINITY;
        lrb_step_report r;
        lrb_status a, b, c = -1;
        int small = 0;
        lrb_state_init(p, s0, n);
        a = ramp(p, s0, s1, n, 0, 0, st[0], st[1], 50);
        b = a == LRB_OK ? repro_step(p, s0, s1, n, target[0], target[1], f, k, &r) : a;
        if (b == LRB_OK) {
            dev = repro_resolve(p, s1, n, target[0], target[1]);
            memcpy(s0, s1, n * sizeof(double));
            c = repro_step(p, s0, s1, n, target[0] + 1e-3, target[1] - 1e-3, f, k, &r);
            small = c == LRB_OK && repro_finite(f, 3) && repro_finite(k, 6);
        }
        repro_check(l, a == LRB_OK && b == LRB_OK && repro_finite(s0, n) && dev <= REPRO_FIXED_POINT_TOL && small,
                    "%s: path to (u, w) = (%g, %g) %s, to the target (%g, %g) %s, re-solve deviation "
                    "%.2e, small step %s", strrchr(path, '/') ? strrchr(path, '/') + 1 : path, st[0], st[1],
                    lrb_status_name(a), target[0], target[1], lrb_status_name(b), dev, lrb_status_name(c));
        free(s0);
        free(s1);
    }
    lrb_params_free(p);
}

int repro_tension_code(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    tension_code(&l);
    return l.failures;
}

int repro_resolve_grid(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    resolve_grid(&l);
    return l.failures;
}

int repro_record(const char *path, char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    record(&l, path);
    return l.failures;
}
