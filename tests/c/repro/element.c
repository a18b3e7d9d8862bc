/*
 * Element and documentation reproducers: tangent_none_sens.c, sticky_args.c.
 * tangent_none_sens: docs/ffi.md once said that LRB_TANGENT_NONE/_ELASTIC carry the
 * sensitivities of state0 over; the kernel writes the trial's own. The docs now say so,
 * and this checks it: the records of NONE, ELASTIC and CONSISTENT are bit-identical.
 * sticky_args: a set_trial refused for its arguments (dt < 0, NULL input) was not sticky,
 * so a host that drops return codes committed the previous trial. Expected (and checked):
 * every failed set_trial is the sticky status and commit is refused until a successful
 * trial or a revert.
 */
#include "repro.h"

static void tangent_kinds(repro_log *l, lrb_params *p) {
    size_t n = repro_state_len(p);
    double *s0 = (double *)calloc(n, sizeof(double)), *s[3], f[3], k[6], d[2] = {20.0, 1.0};
    static const lrb_tangent_kind kinds[3] = {LRB_TANGENT_NONE, LRB_TANGENT_ELASTIC, LRB_TANGENT_CONSISTENT};
    int i, rc = 0;
    lrb_state_init(p, s0, n);
    for (i = 0; i < 3; i++) {
        lrb_step_report r;
        r.dt_scale = 1;
        s[i] = (double *)calloc(n, sizeof(double));
        rc |= lrb_integrate(p, s0, s[i], n, d, 0.0, kinds[i], f, k, &r);
    }
    repro_check(l, rc == 0 && memcmp(s[0], s[2], n * sizeof(double)) == 0 &&
                       memcmp(s[1], s[2], n * sizeof(double)) == 0 &&
                       memcmp(s[0] + 9, s0 + 9, 14 * sizeof(double)) != 0,
                "tangent_none_sens: the NONE, ELASTIC and CONSISTENT records are identical and "
                "carry the trial's sensitivities, not state0's");
    for (i = 0; i < 3; i++) {
        free(s[i]);
    }
    free(s0);
}

static void sticky(repro_log *l, lrb_params *p) {
    lrb_element *e = NULL;
    double in[2] = {10, 1}, bad[2] = {NAN, 1}, tens[2] = {0, -5};
    int c;
    lrb_element_new(p, &e);
    for (c = 0; c < 4; c++) {
        lrb_status rc, st, cm;
        lrb_element_set_trial(e, in, 2, 0, NULL);
        switch (c) {
        case 0: rc = lrb_element_set_trial(e, in, 3, 0, NULL); break;
        case 1: rc = lrb_element_set_trial(e, bad, 2, 0, NULL); break;
        case 2: rc = lrb_element_set_trial(e, in, 2, -1.0, NULL); break;
        default: rc = lrb_element_set_trial(e, NULL, 2, 0, NULL); break;
        }
        st = lrb_element_status(e);
        cm = lrb_element_commit(e);
        repro_check(l, rc != LRB_OK && st == rc && cm == LRB_ERR_TRIAL_FAILED,
                    "sticky_args case %d: set_trial -> %s, status %s, commit %s", c,
                    lrb_status_name(rc), lrb_status_name(st), lrb_status_name(cm));
        lrb_element_revert_to_last_commit(e);
    }
    {
        lrb_status rc = lrb_element_set_trial(e, tens, 2, 0, NULL);
        repro_check(l, rc == LRB_OK && lrb_element_status(e) == LRB_OK && lrb_element_commit(e) == LRB_OK,
                    "sticky_args w = -5 (tension is solved): set_trial %s, commit OK", lrb_status_name(rc));
    }
    lrb_element_free(e);
}

int repro_tangent_none_sens(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    tangent_kinds(&l, p);
    lrb_params_free(p);
    return l.failures;
}

int repro_sticky_args(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = repro_thesis();
    sticky(&l, p);
    lrb_params_free(p);
    return l.failures;
}
