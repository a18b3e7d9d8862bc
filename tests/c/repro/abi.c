/*
 * ABI contract reproducers of the 0.3 fuzz: lateral_stiffness_nan.c, import_nonfinite_force.c,
 * dt_scale_biaxial_no_convergence.c, to_units_non_utf8.c, from_values_negative_zero.c,
 * record_lengths_doc.c. Each once broke a promise of lrb.h; each check below is that
 * promise: no NaN with LRB_OK, an import refuses what no committed state holds, dt_scale
 * min(in, 0.25) for every NO_CONVERGENCE, only documented statuses, a bit-exact flat
 * round trip, record lengths that are the fixed part plus the history block.
 */
#include "repro.h"

#include <float.h>

/* lateral_stiffness_nan: on the cavitation plateau (w = -100) the response is finite with
 * LRB_OK: dF/du at fixed w, the tangent's first entry (P depends on neither input). */
int repro_lateral_stiffness_nan(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    lrb_element *e = NULL;
    double us[3] = {0.0, 5.0, 50.0};
    int i;
    lrb_element_new(p, &e);
    for (i = 0; i < 3; i++) {
        double in[2], k = NAN, t[6] = {0};
        size_t n = 0, nt = 0;
        lrb_status rc, rr;
        in[0] = us[i];
        in[1] = -100.0;
        rc = lrb_element_set_trial(e, in, 2, 0.0, NULL);
        rr = lrb_element_response(e, LRB_RESPONSE_LATERAL_STIFFNESS, &k, 1, &n);
        lrb_element_response(e, LRB_RESPONSE_TANGENT, t, 6, &nt);
        repro_check(&l, rc == LRB_OK && rr == LRB_OK && n == 1 && isfinite(k) && k == t[0] && t[4] == 0.0,
                    "lateral_stiffness_nan u = %g, w = -100: set_trial %s, response %s, %g = dF/du %g (dP/dw %g)",
                    us[i], lrb_status_name(rc), lrb_status_name(rr), k, t[0], t[4]);
    }
    lrb_element_free(e);
    lrb_params_free(p);
    return l.failures;
}

/* import_nonfinite_force: a two-node record whose rotation entry is -DBL_MAX is refused
 * (LRB_ERR_INVALID_STATE naming it), the element keeps finite forces. */
static void import_one(repro_log *l, const char *what, lrb_element *e, const char *entry, size_t off) {
    size_t n = lrb_element_state_len(e), nf = lrb_element_force_len(e);
    double *s = (double *)calloc(n, sizeof(double)), f[12];
    lrb_status rc, rf;
    lrb_element_committed_state(e, s, n);
    s[off] = -DBL_MAX;
    rc = lrb_element_set_committed_state(e, s, n);
    repro_check(l, rc == LRB_ERR_INVALID_STATE && strstr(repro_message(), entry) != NULL,
                "import_nonfinite_force %s: %s = -DBL_MAX refused: %s (%s)", what, entry,
                lrb_status_name(rc), repro_message());
    rf = lrb_element_resisting_force(e, f, nf);
    repro_check(l, rf == LRB_OK && repro_finite(f, nf), "import_nonfinite_force %s: forces stay finite", what);
    free(s);
}

int repro_import_nonfinite_force(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    size_t o3 = 0, o2 = 0;
    lrb_geometry3d g3 = {{0, 0, 0}, {0, 0, 117}, {0, 0, 0}, {0, 0, 0}, 0.5, -1, -1};
    lrb_geometry2d g2 = {{0, 0}, {0, 117}, {0, 0}, 0.5, -1};
    lrb_element *e3 = NULL, *e2 = NULL;
    lrb_element3d_state_offset(p, "rx_I", &o3);
    lrb_element2d_state_offset(p, "rz_I", &o2);
    lrb_element_new_3d(p, &g3, &e3);
    lrb_element_new_2d(p, &g2, &e2);
    import_one(&l, "3-D", e3, "rx_I", o3);
    import_one(&l, "2-D", e2, "rz_I", o2);
    lrb_element_free(e3);
    lrb_element_free(e2);
    lrb_params_free(p);
    return l.failures;
}

/* dt_scale_biaxial_no_convergence: the 3-D biaxial lead-core step that did not converge
 * reported dt_scale 0.5 where min(in, 0.25) is documented. The dt_scale is now keyed on
 * the status (0.25 for every NO_CONVERGENCE, tested in ffi/src/lib.rs), and this step no
 * longer fails: the lead-core step has a second start. */
static const double DT_V[18] = {752.96191546228897, 123.43798331171323, 3.074878806619938, 32, 5.6911635164759291,
                                0.0017995652893269725, -2, 0, 0.35683174946026253, 0.0037294482666735537,
                                0.11959277379305799, 16, 0.52105186802866987, 0.27529040243360769,
                                3.2608890811947195, 0.88637836897058941, 0.14393478819384548, 1.1173155673152484};
static const double DT_U1[12] = {-0x1.0d09504816dbp-2, 0x1.0ad09d427345ep+1, -0x1.0ada711cf3e25p+2, 0, 0, 0,
                                 0x1.bc7afbb29bf68p+6, 0x1.9cdda4e5f708fp+7, 0x1.008f2a6f40b67p+8, 0, 0, 0};
static const double DT_U2[12] = {0, 0, 0, 0, 0, 0, 0x1.b36dbd615a0f6p+7, 0x1.42bd96ee6f49dp+9,
                                 0x1.8427c1a14c18p+9, 0, 0, 0};

int repro_dt_scale_biaxial(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = NULL;
    lrb_element *e = NULL;
    lrb_geometry3d g = {{0, 0, 0}, {87.172126272417657, 253.74470172008188, -239.11325403972864}, {0, 0, 0}, {0, 0, 0}, 0.5, -1, -1};
    size_t n;
    double *s0, *s1, f[12], *k = (double *)calloc(144, sizeof(double));
    lrb_step_report rep = {1.0, 0, 0, 0, 0, 0}, rk = {1.0, 0, 0, 0, 0, 0}, small = {0.1, 0, 0, 0, 0, 0};
    lrb_status rc, rc2, rc3;
    if (lrb_params_from_values(DT_V, 18, &p) != LRB_OK || lrb_element_new_3d(p, &g, &e) != LRB_OK ||
        lrb_element_set_trial(e, DT_U1, 12, 0.0, NULL) != LRB_OK || lrb_element_commit(e) != LRB_OK) {
        repro_check(&l, 0, "dt_scale_biaxial: the set-up step succeeds");
        free(k);
        return l.failures;
    }
    n = lrb_element_state_len(e);
    s0 = (double *)calloc(n, sizeof(double));
    s1 = (double *)calloc(n, sizeof(double));
    lrb_element_committed_state(e, s0, n);
    rc = lrb_element_set_trial(e, DT_U2, 12, 0.0, &rep);
    /* The biaxial lead-core step now converges (its second start, the elastic trial
     * returned to the saturation circle): the trial succeeds in the handle and the kernel,
     * and a failed one would get min(in, 0.25) whatever its source (the status-keyed cut,
     * tested for every step error in ffi/src/lib.rs). */
    repro_check(&l, rc == LRB_OK, "dt_scale_biaxial: the handle's trial that failed in the biaxial lead-core step succeeds: %s",
                lrb_status_name(rc));
    rc2 = lrb_integrate_3d(p, &g, s0, s1, n, DT_U2, 0.0, LRB_TANGENT_CONSISTENT, f, k, &rk);
    rc3 = lrb_integrate_3d(p, &g, s0, s1, n, DT_U2, 0.0, LRB_TANGENT_CONSISTENT, f, k, &small);
    repro_check(&l, rc2 == LRB_OK && rc3 == LRB_OK, "dt_scale_biaxial: the kernel's step succeeds too: %s, %s",
                lrb_status_name(rc2), lrb_status_name(rc3));
    free(s0);
    free(s1);
    free(k);
    lrb_element_free(e);
    lrb_params_free(p);
    return l.failures;
}

/* to_units_non_utf8: a unit name that is not UTF-8 is an unknown name: LRB_ERR_INVALID_PARAMS
 * naming `units`, as for "furlong-s" (it was LRB_ERR_PARSE, not documented there). */
int repro_to_units_non_utf8(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis(), *q = NULL;
    lrb_status rc = lrb_params_to_units(p, "\xff-mm-s", &q);
    repro_check(&l, rc == LRB_ERR_INVALID_PARAMS && q == NULL && strstr(repro_message(), "units") != NULL &&
                        repro_message_clean(1024),
                "to_units_non_utf8: \"\\xff-mm-s\" -> %s (%s)", lrb_status_name(rc), repro_message());
    rc = lrb_params_preset("\xff", &q);
    repro_check(&l, rc == LRB_ERR_UNKNOWN_NAME && q == NULL, "to_units_non_utf8: preset \"\\xff\" -> %s",
                lrb_status_name(rc));
    repro_check(&l, lrb_response_id("\xff") == -1, "to_units_non_utf8: response id of \"\\xff\" is -1");
    lrb_params_free(p);
    return l.failures;
}

/* from_values_negative_zero: every accepted flat array comes back bit for bit: -0.0 in
 * entry 12 (no lead core), 7 and 9, and junk in entries 13-17 without a core. */
int repro_from_values_negative_zero(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    double v[18] = {152, 30, 3, 20, 3, 1.08e-3, -2, 0, 0.25, 0, 0, 20, -0.0, 0, 0, 0, 0, 0};
    int c;
    for (c = 0; c < 3; c++) {
        double w[18];
        lrb_params *p = NULL;
        lrb_status rc, r2 = LRB_OK;
        if (c == 1) {
            v[7] = -0.0;
            v[9] = -0.0;
        }
        if (c == 2) {
            v[13] = NAN;
            v[14] = -0.0;
            v[15] = 1e300;
        }
        rc = lrb_params_from_values(v, 18, &p);
        if (rc == LRB_OK) {
            r2 = lrb_params_to_values(p, w, 18);
        }
        repro_check(&l, rc == LRB_OK && r2 == LRB_OK && memcmp(v, w, sizeof v) == 0,
                    "from_values_negative_zero case %d: from %s, to %s, arrays bit-identical", c,
                    lrb_status_name(rc), lrb_status_name(r2));
        lrb_params_free(p);
    }
    return l.failures;
}

/* record_lengths_doc: the record lengths are the fixed parts plus the history blocks
 * (20 springs; the 3-D grid's cells) plus the nodal DOF (docs/ffi.md's quotes of them are
 * checked by ffi/tests/docs.rs). */
int repro_record_lengths_doc(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    size_t a = 0, b = 0, c = 0, d = 0, cells = 0;
    lrb_state_len(p, &a);
    lrb_element2d_state_len(p, &b);
    lrb_state3d_len(p, &c);
    lrb_element3d_state_len(p, &d);
    {
        size_t k = 0;
        char name[32];
        for (;;) {
            snprintf(name, sizeof name, "eps_max[%u]", (unsigned)k);
            if (lrb_state3d_offset(p, name, &cells) != LRB_OK) {
                break;
            }
            k++;
        }
        cells = k;
    }
    repro_check(&l, a == LRB_STATE_FIXED_LEN + 20 && b == a + 6,
                "record_lengths_doc: 2-D %zu = fixed + 20 springs, two-node %zu = + 6", a, b);
    repro_check(&l, cells > 0 && c == LRB_STATE3D_FIXED_LEN + cells && d == c + 12,
                "record_lengths_doc: 3-D %zu = fixed + %zu cells, two-node %zu = + 12", c, cells, d);
    lrb_params_free(p);
    return l.failures;
}
