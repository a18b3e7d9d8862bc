/*
 * Solver reproducers of the ABI 0.3 campaign: units_equivalence_convergence.c. The same
 * heated bearing converged in kN-mm-s only: at the committed point the springs that set
 * their memory sat on the envelope or on the unloading line by the rounding of their
 * strains. Expected (and checked): it converges in N-m-s, kN-mm-s and kip-in-s alike.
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
    if (lrb_params_from_toml(UEC_TXT, strlen(UEC_TXT), &p) != LRB_OK) {
        repro_check(&l, 0, "units_equivalence_convergence: the TOML parameter set is accepted");
        return l.failures;
    }
    for (int s = 0; s < 3; s++) {
        lrb_params *q = NULL;
        lrb_element *e = NULL;
        int k, steps = (int)(sizeof UEC_IN / sizeof UEC_IN[0]);
        if (lrb_params_to_units(p, units[s], &q) != LRB_OK || lrb_element_new(q, &e) != LRB_OK) {
            repro_check(&l, 0, "units_equivalence_convergence: %s set and element made", units[s]);
            lrb_params_free(q);
            continue;
        }
        for (k = 0; k < steps; k++) {
            double x[2] = {UEC_IN[k][0] * per_m[s], UEC_IN[k][1] * per_m[s]};
            char m[512] = "";
            lrb_status c = lrb_element_set_trial(e, x, 2, dt, NULL);
            if (c != LRB_OK) {
                lrb_last_error_message(m, sizeof m);
            }
            repro_check(&l, c == LRB_OK, "units_equivalence_convergence: %s trial %d (u = %.6g m) -> %s %s", units[s], k,
                        UEC_IN[k][0], lrb_status_name(c), m);
            if (c != LRB_OK) {
                break;
            }
            lrb_element_commit(e);
        }
        lrb_element_free(e);
        lrb_params_free(q);
    }
    lrb_params_free(p);
    return l.failures;
}
