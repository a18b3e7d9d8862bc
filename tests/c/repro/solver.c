/*
 * Solver reproducers of the ABI 0.3 campaign: units_equivalence_convergence.c,
 * no_recovery_with_smaller_steps.c, extreme_params_first_step.c. units: the same heated
 * bearing converged in kN-mm-s only: at the committed point the springs that set their memory sat on the envelope or
 * on the unloading line by the rounding of their strains. Expected (and checked): every
 * trial has the same status in N-m-s, kN-mm-s and kip-in-s.
 */
#include "repro.h"

static const char UEC_TXT[] =
    "name = \"fuzz\"\n"
    "units = \"N-m-s\"\n"
    "\n"
    "[geometry]\n"
    "outer_diameter = 0.09889340768273433\n"
    "inner_diameter = 0.038133799164434538\n"
    "rubber_layer_thickness = 0.0055784451137836696\n"
    "rubber_layers = 46\n"
    "shim_thickness = 0.0045906848149266924\n"
    "\n"
    "[rubber]\n"
    "shear_modulus = 1207202.5440074059\n"
    "shape_factor = 3.6241964453433257\n"
    "shear_softening = 0.32075232485977945\n"
    "tension_post_yield_ratio = 0.0\n"
    "tension_envelope = \"plateau\"\n"
    "tension_damage = 0.5\n" /* the schema's default when the fuzzer found it */
    "\n"
    "[section]\n"
    "springs = 26\n"
    "\n"
    "[lead]\n"
    "stiffness = 15272942.96708988\n"
    "alpha = 0.0091798963757255599\n"
    "yield_displacement = 0.015187859834680633\n"
    "exponent = 2.5145599540992638\n"
    "beta = 0.15170862896828602\n"
    "gamma = 0.76655636518655701\n"
    "\n"
    "[lead.heating]\n"
    "strength_decay = 0.012034237888996758\n"
    "steel_conductivity = 29.463792576799374\n"
    "steel_diffusivity = 2.7523220317569697e-05\n"
    "cutoff_temperature = 209.83533019367135\n"
    "molten_strength = 0.006819759926821491\n"
    "\n"
    "[limits]\n"
    "displacement_capacity = 1.0102529611473936\n";
static const double UEC_IN[][2] = {{0x0p+0, 0x1.8f9c04ee406efp-11}, {0x1.293aae1a6993fp-2, 0x1.e0db72dcbeae8p-14}, {0x1.718573523bap-2, 0x1.494f6b4009ae2p-12}, {0x1.44558337aced6p-3, 0x1.cbe4c668610abp-14}};

int repro_units_equivalence_convergence(char *buf, size_t len) {
    static const char *units[3] = {"N-m-s", "kN-mm-s", "kip-in-s"};
    static const double per_m[3] = {1.0, 1000.0, 1.0 / 0.0254};
    repro_log l = repro_open(buf, len);
    const double dt = 0x1.11cfae88d7c42p-5;
    lrb_params *p = NULL;
    lrb_status status[3][4];
    int s, k, steps = (int)(sizeof UEC_IN / sizeof UEC_IN[0]), ok = 0, same = 1;
    if (lrb_params_from_toml(UEC_TXT, strlen(UEC_TXT), &p) != LRB_OK) {
        repro_check(&l, 0, "units_equivalence_convergence: the TOML parameter set is accepted");
        return l.failures;
    }
    for (s = 0; s < 3; s++) {
        lrb_params *q = NULL;
        lrb_element *e = NULL;
        if (lrb_params_to_units(p, units[s], &q) != LRB_OK || lrb_element_new(q, &e) != LRB_OK) {
            repro_check(&l, 0, "units_equivalence_convergence: %s set and element made", units[s]);
            lrb_params_free(q);
            lrb_params_free(p);
            return l.failures;
        }
        for (k = 0; k < steps; k++) {
            double x[2];
            x[0] = UEC_IN[k][0] * per_m[s];
            x[1] = UEC_IN[k][1] * per_m[s];
            status[s][k] = lrb_element_set_trial(e, x, 2, dt, NULL);
            if (status[s][k] == LRB_OK) {
                lrb_element_commit(e);
            }
        }
        lrb_element_free(e);
        lrb_params_free(q);
    }
    for (k = 0; k < steps; k++) {
        same &= status[0][k] == status[1][k] && status[0][k] == status[2][k];
        ok += status[0][k] == LRB_OK;
        repro_say(&l, "  trial %d (u = %.6g m): N-m-s %s, kN-mm-s %s, kip-in-s %s\n", k, UEC_IN[k][0],
                  lrb_status_name(status[0][k]), lrb_status_name(status[1][k]), lrb_status_name(status[2][k]));
    }
    repro_check(&l, same && ok >= 3,
                "units_equivalence_convergence: every trial has the same status in N-m-s, kN-mm-s and kip-in-s "
                "(%d of %d succeed)", ok, steps);
    lrb_params_free(p);
    return l.failures;
}

/* no_recovery_with_smaller_steps: from a committed record with the column tilted to
 * 1.5393 rad (within 1e-3 rad of the range's limit 0.49 pi), the step to the target and
 * every cut down to 2^-12 of it failed with the recoverable LRB_ERR_NO_CONVERGENCE, so a
 * host cut the step forever. Every cut's equilibrium lies past the tilt limit (the column
 * rolls over). Expected (and checked): the step and every cut either succeed or fail
 * with a non-recoverable status (here LRB_ERR_OUT_OF_RANGE naming the tilt), never a
 * recoverable one that no cut rescues. */
static const double NRS_V[18] = {0x1.03452842f5f01p+8,0x0p+0,0x1.7c4a553dd8fe7p+3,0x1.28p+5,0x1.3d77a77c1ff1ap+2,0x1.549b84665480ap-12,-0x1p+0,0x1.bbe680854c91p-2,0x1.6d5de6d4c3452p-2,0x1.efa9437ac407ep-13,0x1.2964186eae864p-1,0x1.8p+2,0x1.545d4ae9acf9ap+4,0x1.07b52e621cd9ep-2,0x1.2d3d0033deba7p+3,0x1.26a2d02e42f1cp-1,0x1.44478d2973f34p-4,0x1.073520b07887ap+0};
static const double NRS_S0[] = {0x1.33d8b97fff833p+9,0x1.621df79068eb4p-2,0x1.07a286aa798ep+6,-0x1.2b1f36a982be2p+9,0x1.8a0f72d6dbde6p+0,0x1.0e87d60e50a4p+4,0x1.349049792c9c2p-5,0x1.b52ff3d047588p+11,0x1.f8a11c4fd9aeep+2,0x1.2444c317f8091p+1,0x1.220fedadd8fe4p-6,-0x1.c80d37bb88691p-2,0x1.02f7822b0d64cp+0,0x1.89cf6626372c7p-11,-0x1.3f6089e38d97ap-16,0x1.19ac5befd359bp-1,0x1.f5b4dcae45c84p-1,0x1.47fb1bbd678f9p-10,-0x1.7f8b81aeedb3ap-15,0x1.5e9d4fd8eb9e3p+2,0x0p+0,0x1.2c5f2c7d0139dp-19,0x0p+0,0x0p+0,0x0p+0,0x1.4bbd1598ac35dp-1,0x1.4bbd1598ac35dp-1,0x1.9d83b73077487p-2,0x1.471a865f2c4a5p-3,0x0p+0,0x0p+0,0x0p+0};
static const double NRS_T[2] = {0x1.154d4b99fc32ap+10,0x1.621df79068eb4p-2};

int repro_no_recovery_with_smaller_steps(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = NULL;
    size_t n = 0;
    int d, recoverable = 0, ok = 0;
    double s1[64], f[3], k[6];
    if (lrb_params_from_values(NRS_V, NRS_V[12] == 0 ? 12 : 18, &p) != LRB_OK) {
        repro_check(&l, 0, "no_recovery_with_smaller_steps: the parameter set is accepted");
        return l.failures;
    }
    lrb_state_len(p, &n);
    for (d = 0; d <= 12 && n == sizeof NRS_S0 / sizeof NRS_S0[0]; d++) {
        double fr = ldexp(1.0, -d), mid[2];
        lrb_status c;
        lrb_step_report r;
        r.dt_scale = 1;
        mid[0] = NRS_S0[0] + fr * (NRS_T[0] - NRS_S0[0]);
        mid[1] = NRS_S0[1] + fr * (NRS_T[1] - NRS_S0[1]);
        c = lrb_integrate(p, NRS_S0, s1, n, mid, 0.0, LRB_TANGENT_CONSISTENT, f, k, &r);
        ok += c == LRB_OK;
        recoverable += c != LRB_OK && lrb_status_is_recoverable(c);
    }
    repro_check(&l, n == sizeof NRS_S0 / sizeof NRS_S0[0] && (ok > 0 || recoverable == 0),
                "no_recovery_with_smaller_steps: of the step and its 12 cuts, %d succeed and %d fail "
                "recoverably (a recoverable failure only where a cut succeeds)", ok, recoverable);
    lrb_params_free(p);
    return l.failures;
}

/* extreme_params_first_step: an accepted set (lead.alpha = 1 - 1e-16, a slender bearing,
 * H/Do 4.5) could not take its first step from the virgin record, and cuts of 1/8 to 1/32
 * gave the non-recoverable LRB_ERR_OUT_OF_RANGE on eps0 (a spurious root shortening the
 * rubber past its thickness under a small tension) while 1/64 converged. A root past the
 * thickness now fails its attempt, and is the step's error only when the shortening asked
 * for exceeds the rubber's thickness. Expected (and checked): a host that halves the step
 * while the status is recoverable reaches a success, and no cut fails non-recoverably. */
static const double EPF_V[18] = {70.382328123604026, 30.513586120533567, 9.2470974689374277, 24, 4.0327138897061658, 0.00047518893448661442, -2, 0,
    0.26296259289530072, 0.002352047514236383, 0.38773264843668964, 20, 9.8702416829238899, 0.99999999999999989, 4.7182889789641909,
    1.3261533647772423, -0.14169886887016461, 0.8291401629488736};

int repro_extreme_params_first_step(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = NULL;
    size_t n = 0;
    int e, first_ok = -1, fatal = 0;
    double s0[64], s1[64], f[3], k[6], d[2] = {-263.51459569747635, -1.1406087805129839};
    if (lrb_params_from_values(EPF_V, 18, &p) != LRB_OK) {
        repro_check(&l, 0, "extreme_params_first_step: the parameter set is accepted");
        return l.failures;
    }
    lrb_state_len(p, &n);
    lrb_state_init(p, s0, n);
    for (e = 0; e <= 12; e++) {
        double x[2];
        lrb_status rc;
        lrb_step_report r;
        r.dt_scale = 1;
        x[0] = ldexp(d[0], -e);
        x[1] = ldexp(d[1], -e);
        rc = lrb_integrate(p, s0, s1, n, x, 0.0, LRB_TANGENT_CONSISTENT, f, k, &r);
        if (rc == LRB_OK && first_ok < 0) {
            first_ok = e;
        }
        fatal += rc != LRB_OK && !lrb_status_is_recoverable(rc);
    }
    repro_check(&l, first_ok >= 0 && fatal == 0,
                "extreme_params_first_step: halving reaches a success (first at 2^-%d) and %d cuts fail "
                "non-recoverably", first_ok, fatal);
    lrb_params_free(p);
    return l.failures;
}
