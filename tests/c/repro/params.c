/*
 * Parameter reproducers: params_panic.c, params_negative_derived.c, params_threshold.c,
 * ignored_lead_nan.c. Observed on ABI 0.1: panics (status 99) from parameter input, and
 * parameter sets accepted whose derived quantities were zero, negative or infinite.
 * Expected (and checked): LRB_ERR_INVALID_PARAMS naming the field, or a parameter set
 * whose derived quantities are finite and > 0 and whose virgin state and initial tangent
 * exist.
 */
#include "repro.h"

/* The thesis-lrb values with entry `idx` set to `val` (and Di = 0 when Do changes). */
static void values_with(double *v, int idx, double val) {
    lrb_params *base = repro_thesis();
    lrb_params_to_values(base, v, 18);
    lrb_params_free(base);
    v[idx] = val;
    if (idx == 0) {
        v[1] = 0;
    }
}

/* Accepted and usable, or refused with INVALID_PARAMS naming `field`. */
static void accepted_or_named(repro_log *l, const double *v, const char *field, const char *what) {
    lrb_params *p = NULL;
    lrb_status rc = lrb_params_from_values(v, 18, &p);
    if (rc != LRB_OK) {
        const char *m = repro_message();
        repro_check(l, rc == LRB_ERR_INVALID_PARAMS && strstr(m, field) != NULL,
                    "%s: refused with %s naming %s: %.160s", what, lrb_status_name(rc), field, m);
        return;
    }
    {
        lrb_bearing_info bi;
        size_t n = repro_state_len(p);
        double *s = (double *)calloc(n, sizeof(double)), t[6];
        int derived, virgin;
        lrb_params_info(p, &bi);
        derived = bi.height > 0 && bi.bonded_area > 0 && bi.shear_stiffness > 0 &&
                  bi.rotational_stiffness > 0 && bi.critical_load > 0 && isfinite(bi.height) &&
                  isfinite(bi.bonded_area) && isfinite(bi.shear_stiffness) &&
                  isfinite(bi.rotational_stiffness) && isfinite(bi.critical_load);
        virgin = lrb_state_init(p, s, n) == LRB_OK && lrb_initial_tangent(p, t) == LRB_OK &&
                 repro_finite(t, 6) && repro_finite(s, n);
        repro_check(l, derived && virgin,
                    "%s: accepted with finite positive derived quantities (kth %g, Pcr %g) and a "
                    "virgin state", what, bi.rotational_stiffness, bi.critical_load);
        free(s);
        lrb_params_free(p);
    }
}

static const char *const FIELDS[18] = {
    "geometry.outer_diameter", "geometry.inner_diameter", "geometry.rubber_layer_thickness",
    "geometry.rubber_layers", "geometry.shim_thickness", "rubber.shear_modulus",
    "rubber.shape_factor", "rubber.bulk_modulus", "rubber.shear_softening",
    "rubber.cavitation_stress", "rubber.tension_post_yield_ratio", "section.springs",
    "lead.stiffness", "lead.alpha", "lead.yield_displacement", "lead.exponent", "lead.beta",
    "lead.gamma"};

/* params_panic.c: the values that made the library panic. */
static void panics(repro_log *l) {
    static const struct { int idx; double val; } cases[] = {
        {0, 1e-300}, {0, 1e200}, {0, 1e155}, {0, 1e100}, {2, 1e200}, {4, 1e300},
        {5, 1e300},  {6, 1e200}, {12, 1e300}, {14, 1e-300}};
    size_t i;
    const char *toml =
        "[geometry]\nouter_diameter = 1e200\ninner_diameter = 0\nrubber_layer_thickness = 3\n"
        "rubber_layers = 20\nshim_thickness = 3\n[rubber]\nshear_modulus = 1.08e-3\n"
        "shape_factor = \"hole-free\"\n";
    lrb_params *p = NULL;
    lrb_status rc;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double v[18];
        char what[96];
        values_with(v, cases[i].idx, cases[i].val);
        snprintf(what, sizeof what, "params_panic %s = %g", FIELDS[cases[i].idx], cases[i].val);
        accepted_or_named(l, v, FIELDS[cases[i].idx], what);
    }
    rc = lrb_params_from_toml(toml, strlen(toml), &p);
    repro_check(l, rc == LRB_ERR_INVALID_PARAMS && strstr(repro_message(), "geometry.outer_diameter"),
                "params_panic from_toml(outer_diameter = 1e200) refused naming the field");
    lrb_params_free(p);
}

/* params_negative_derived.c: Di ~ Do, and G0 tiny. */
static void negative_derived(repro_log *l) {
    double v[18];
    double w[18] = {1063.9816866581043, 1063.9816866577416, 1.3034486184387657, 11,
                    2.4570560501469951, 0.00074050615008762477, -1, 0, 0.99999999979362564, 0,
                    0.88295914578806045, 14, 0, 0, 0, 0, 0, 0};
    values_with(v, 1, 152.0 * (1 - 1e-12));
    v[0] = 152.0;
    v[6] = -1;
    accepted_or_named(l, v, "geometry.inner_diameter", "negative_derived Di = Do (1 - 1e-12)");
    accepted_or_named(l, w, "geometry.inner_diameter", "negative_derived case 2263 (Do - Di = 3.6e-10)");
    w[8] = 0.25;
    w[10] = 0;
    accepted_or_named(l, w, "geometry.inner_diameter", "negative_derived case 2263, c = 0.25");
    values_with(v, 5, 1e-220);
    accepted_or_named(l, v, "rubber.shear_modulus", "negative_derived G0 = 1e-220");
}

/* params_threshold.c: the bisections for the panic threshold, as a scan of every decade
 * of the four fields: never a panic, never an unusable parameter set. */
static void thresholds(repro_log *l) {
    static const int idx[] = {0, 2, 5, 6};
    size_t j;
    for (j = 0; j < 4; j++) {
        double e;
        int bad = 0, n = 0;
        for (e = -300; e <= 300; e += 10) {
            double v[18];
            lrb_params *p = NULL;
            lrb_status rc;
            values_with(v, idx[j], pow(10.0, e));
            if (idx[j] == 0) {
                v[1] = 30;
            }
            rc = lrb_params_from_values(v, 18, &p);
            n++;
            if (rc == LRB_OK) {
                lrb_bearing_info bi;
                double t[6];
                lrb_params_info(p, &bi);
                bad += !(bi.rotational_stiffness > 0 && isfinite(bi.rotational_stiffness) &&
                         bi.critical_load > 0 && isfinite(bi.critical_load) &&
                         lrb_initial_tangent(p, t) == LRB_OK && repro_finite(t, 6));
            } else {
                bad += rc != LRB_ERR_INVALID_PARAMS || strstr(repro_message(), FIELDS[idx[j]]) == NULL;
            }
            lrb_params_free(p);
        }
        repro_check(l, bad == 0, "params_threshold %s = 1e-300 .. 1e300: %d of %d values neither "
                    "usable nor refused naming the field", FIELDS[idx[j]], bad, n);
    }
}

/* ignored_lead_nan.c: with k = 0 entries 13 to 17 are ignored, NaN included. */
static void ignored_lead(repro_log *l) {
    double v[18] = {152, 30, 3, 20, 3, 1.08e-3, -1, 0, 0.25, 0, 0, 20, 0, 0, 0, NAN, 0, 0};
    lrb_params *p = NULL, *q = NULL;
    lrb_status a = lrb_params_from_values(v, 18, &p), b;
    v[15] = -5;
    b = lrb_params_from_values(v, 18, &q);
    repro_check(l, a == LRB_OK && b == LRB_OK,
                "ignored_lead_nan k = 0: values[15] = NaN -> %s, = -5 -> %s (both ignored)",
                lrb_status_name(a), lrb_status_name(b));
    lrb_params_free(p);
    lrb_params_free(q);
}

int repro_params_panic(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    panics(&l);
    return l.failures;
}

int repro_params_negative_derived(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    negative_derived(&l);
    return l.failures;
}

int repro_params_threshold(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    thresholds(&l);
    return l.failures;
}

int repro_ignored_lead_nan(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    ignored_lead(&l);
    return l.failures;
}
