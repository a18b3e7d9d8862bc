/*
 * C99 test program of the lrb C API, compiled with -std=c99 -pedantic -Wall -Wextra
 * -Werror against the committed include/lrb.h (tests/build.rs) and driven from Rust
 * (tests/tests/c_api.rs), which compares every number with the Rust API bit for bit.
 */
#include "lrb.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- logging -- */

typedef struct {
    char *buf;
    size_t len;
    size_t used;
    int failures;
    int checks;
} log_t;

static void say(log_t *l, const char *fmt, ...) {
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

static void last_message(char *msg, size_t len) {
    size_t full = lrb_last_error_message(msg, len);
    (void)full;
}

static void check(log_t *l, int ok, const char *what) {
    l->checks++;
    if (!ok) {
        l->failures++;
    }
    say(l, "%s %s\n", ok ? "ok  " : "FAIL", what);
}

/* Checks that `got` is `want` and that the thread's last message mentions `needle`. */
static void expect(log_t *l, lrb_status got, lrb_status want, const char *needle,
                   const char *what) {
    char msg[1024];
    int ok = got == want;
    msg[0] = 0;
    if (want != LRB_OK) {
        last_message(msg, sizeof msg);
        if (needle != NULL && strstr(msg, needle) == NULL) {
            ok = 0;
        }
    }
    l->checks++;
    if (!ok) {
        l->failures++;
    }
    say(l, "%s %s: %s (want %s) \"%s\"\n", ok ? "ok  " : "FAIL", what, lrb_status_name(got),
        lrb_status_name(want), msg);
}

static int same(const double *a, const double *b, size_t n) {
    return memcmp(a, b, n * sizeof(double)) == 0;
}

static lrb_params *preset(const char *name) {
    lrb_params *p = NULL;
    if (lrb_params_preset(name, &p) != LRB_OK) {
        return NULL;
    }
    return p;
}

static lrb_params *thesis(void) { return preset("thesis-lrb"); }

/* A record length from one of the length queries (0 if it fails). */
typedef lrb_status (*len_query)(const lrb_params *, size_t *);

static size_t len_of(len_query q, const lrb_params *p) {
    size_t n = 0;
    if (q(p, &n) != LRB_OK) {
        return 0;
    }
    return n;
}

/* n doubles on the heap, zeroed (the record lengths depend on the parameters). */
static double *doubles(size_t n) { return (double *)calloc(n == 0 ? 1 : n, sizeof(double)); }

static lrb_geometry2d vertical(double height) {
    lrb_geometry2d g;
    g.node_i[0] = 0.0;
    g.node_i[1] = 0.0;
    g.node_j[0] = 0.0;
    g.node_j[1] = height;
    g.orientation[0] = 0.0;
    g.orientation[1] = 0.0;
    g.shear_distance = 0.5;
    g.rotational_stiffness = -1.0; /* default k_theta */
    return g;
}

/* ---------------------------------------------------------------- version -- */

int ctest_version(char *buf, size_t len) {
    log_t l = {0};
    char want[64];
    l.buf = buf;
    l.len = len;
    check(&l, lrb_abi_version() == LRB_ABI_VERSION, "lrb_abi_version() == LRB_ABI_VERSION");
    check(&l, LRB_ABI_VERSION == (((uint32_t)LRB_VERSION_MAJOR << 16) | LRB_VERSION_MINOR),
          "LRB_ABI_VERSION is (MAJOR << 16) | MINOR");
    check(&l, LRB_VERSION_MAJOR == 0 && LRB_VERSION_MINOR == 3, "this is ABI 0.3");
    snprintf(want, sizeof want, "%d.%d.%d", LRB_VERSION_MAJOR, LRB_VERSION_MINOR,
             LRB_VERSION_PATCH);
    check(&l, strcmp(lrb_version(), want) == 0, "lrb_version() matches the macros");
    check(&l, strcmp(lrb_status_name(LRB_ERR_NO_CONVERGENCE), "LRB_ERR_NO_CONVERGENCE") == 0,
          "lrb_status_name");
    check(&l, strcmp(lrb_status_name(12345), "LRB_UNKNOWN_STATUS") == 0,
          "lrb_status_name of an unknown code");
    check(&l, strcmp(lrb_status_name(21), "LRB_UNKNOWN_STATUS") == 0,
          "21 (LRB_ERR_TENSION_CAPACITY of ABI 0.1) is retired");
    check(&l, lrb_status_is_recoverable(LRB_ERR_NO_CONVERGENCE) &&
                  !lrb_status_is_recoverable(LRB_OK) &&
                  !lrb_status_is_recoverable(LRB_ERR_NULL_ARGUMENT) &&
                  !lrb_status_is_recoverable(LRB_ERR_BAD_LENGTH) &&
                  !lrb_status_is_recoverable(LRB_ERR_NON_FINITE) &&
                  !lrb_status_is_recoverable(LRB_ERR_PANIC),
          "lrb_status_is_recoverable");
    check(&l, (LRB_LIMIT_TENSION | LRB_LIMIT_CAVITATION | LRB_LIMIT_PAST_CRITICAL |
               LRB_LIMIT_SHEAR_RUPTURE | LRB_LIMIT_DISPLACEMENT_CAPACITY |
               LRB_LIMIT_TENSILE_RUPTURE) == 63,
          "the six LRB_LIMIT_* bits are distinct");
    return l.failures;
}

/* ----------------------------------------------------------------- layout -- */

/* Every entry of one record layout: name, unit and offset agree with the offset lookup;
   returns the number of entries that do not. */
typedef lrb_status (*variable_fn)(const lrb_params *, size_t, const char **, const char **,
                                  const char **, size_t *);
typedef lrb_status (*offset_fn)(const lrb_params *, const char *, size_t *);

static int bad_entries(const lrb_params *p, size_t n, variable_fn var, offset_fn off) {
    size_t i;
    int bad = 0;
    for (i = 0; i < n; i++) {
        const char *name = NULL, *unit = NULL, *descr = NULL;
        size_t offset = 999, found = 999;
        if (var(p, i, &name, &unit, &descr, &offset) != LRB_OK || offset != i ||
            strlen(name) == 0 || strlen(unit) == 0 || strlen(descr) == 0 ||
            off(p, name, &found) != LRB_OK || found != i) {
            bad++;
        }
    }
    return bad;
}

/* The name of entry i of a layout ("" if the call fails). */
static const char *name_at(const lrb_params *p, size_t i, variable_fn var) {
    const char *name = "", *unit, *descr;
    size_t offset;
    if (var(p, i, &name, &unit, &descr, &offset) != LRB_OK) {
        return "";
    }
    return name;
}

int ctest_layout(char *buf, size_t len) {
    log_t l = {0};
    lrb_params *p = thesis(), *e = preset("thesis-elastomeric");
    double values[LRB_PARAM_VALUES_LEN];
    size_t n2, n3, e2, e3, springs, offset, sentinel = 777;
    const char *name, *unit, *descr, *again;
    char msg[128];
    l.buf = buf;
    l.len = len;
    if (p == NULL || e == NULL || lrb_params_to_values(p, values, LRB_PARAM_VALUES_LEN)) {
        return 1;
    }
    springs = (size_t)values[11];
    check(&l, springs == 20, "the thesis bearing has 20 springs per set");

    /* Lengths: the fixed part, then one eps_max[k] per fibre. */
    expect(&l, lrb_state_len(p, &n2), LRB_OK, NULL, "lrb_state_len");
    check(&l, n2 == LRB_STATE_FIXED_LEN + springs,
          "2-D bearing record: LRB_STATE_FIXED_LEN + section.springs");
    say(&l, "     2-D record: %u = %u + %u\n", (unsigned)n2, (unsigned)LRB_STATE_FIXED_LEN,
        (unsigned)springs);
    expect(&l, lrb_state3d_len(p, &n3), LRB_OK, NULL, "lrb_state3d_len");
    check(&l, n3 > LRB_STATE3D_FIXED_LEN + springs,
          "3-D bearing record: LRB_STATE3D_FIXED_LEN + the grid cells of the section");
    say(&l, "     3-D record: %u\n", (unsigned)n3);
    expect(&l, lrb_element2d_state_len(p, &e2), LRB_OK, NULL, "lrb_element2d_state_len");
    check(&l, e2 == n2 + LRB_FRAME2D_DOF, "two-node 2-D record: bearing record + 6");
    expect(&l, lrb_element3d_state_len(p, &e3), LRB_OK, NULL, "lrb_element3d_state_len");
    check(&l, e3 == n3 + LRB_FRAME3D_DOF, "two-node 3-D record: bearing record + 12");
    check(&l, len_of(lrb_state_len, e) == n2, "same spring count, same length (elastomeric)");
    expect(&l, lrb_state_len(NULL, &sentinel), LRB_ERR_NULL_ARGUMENT, "`p`",
           "lrb_state_len NULL params");
    check(&l, sentinel == 777, "nothing written by the failed length query");
    expect(&l, lrb_element3d_state_len(p, NULL), LRB_ERR_NULL_ARGUMENT, "`len`",
           "lrb_element3d_state_len NULL len");

    /* Names, units and offsets of every entry of every layout. */
    check(&l, bad_entries(p, n2, lrb_state_variable, lrb_state_offset) == 0,
          "2-D record: name, unit, description, offset and lookup agree");
    check(&l, bad_entries(p, n3, lrb_state3d_variable, lrb_state3d_offset) == 0,
          "3-D record: name, unit, description, offset and lookup agree");
    check(&l, bad_entries(p, e2, lrb_element2d_state_variable, lrb_element2d_state_offset) == 0,
          "two-node 2-D record: name, unit, description, offset and lookup agree");
    check(&l, bad_entries(p, e3, lrb_element3d_state_variable, lrb_element3d_state_offset) == 0,
          "two-node 3-D record: name, unit, description, offset and lookup agree");

    /* The fixed part: eps0 replaced P; eps_max_peak closes it. */
    check(&l, lrb_state_offset(p, "eps0", &offset) == LRB_OK && offset == 6,
          "2-D offset of eps0 (6)");
    check(&l, lrb_state_offset(p, "eps_max_peak", &offset) == LRB_OK &&
                  offset == LRB_STATE_FIXED_LEN - 1,
          "eps_max_peak ends the fixed part");
    check(&l, strcmp(name_at(p, 18, lrb_state_variable), "deps0/dw") == 0,
          "entry 18 is deps0/dw");
    expect(&l, lrb_state_offset(p, "P", &offset), LRB_ERR_UNKNOWN_NAME, "\"P\"",
           "P is no longer a state variable (eps0 is the unknown)");
    check(&l, lrb_state3d_offset(p, "z_y", &offset) == LRB_OK && offset == 13 &&
                  lrb_state3d_offset(p, "eps0", &offset) == LRB_OK && offset == 10,
          "3-D offsets of z_y (13) and eps0 (10)");

    /* The history block: eps_max[k], round trip by name. */
    check(&l, lrb_state_offset(p, "eps_max[0]", &offset) == LRB_OK &&
                  offset == LRB_STATE_FIXED_LEN,
          "eps_max[0] is the first entry after the fixed part");
    name = name_at(p, LRB_STATE_FIXED_LEN, lrb_state_variable);
    check(&l, strcmp(name, "eps_max[0]") == 0, "entry LRB_STATE_FIXED_LEN is called eps_max[0]");
    check(&l, lrb_state_variable(p, LRB_STATE_FIXED_LEN, &name, &unit, &descr, &offset) ==
                      LRB_OK &&
                  strcmp(unit, "1") == 0 && strstr(descr, "cavitation") != NULL,
          "eps_max[0] is a strain (unit 1) past cavitation");
    snprintf(msg, sizeof msg, "eps_max[%u]", (unsigned)(springs - 1));
    check(&l, lrb_state_offset(p, msg, &offset) == LRB_OK && offset == n2 - 1,
          "the last spring's memory is the last entry of the 2-D record");
    snprintf(msg, sizeof msg, "eps_max[%u]", (unsigned)springs);
    expect(&l, lrb_state_offset(p, msg, &offset), LRB_ERR_UNKNOWN_NAME, "eps_max[20]",
           "eps_max[springs] is past the 2-D record");
    check(&l, lrb_state3d_offset(p, msg, &offset) == LRB_OK && offset == LRB_STATE3D_FIXED_LEN +
                                                                            springs,
          "the 3-D record has more fibres than springs");
    expect(&l, lrb_state_offset(p, "eps_max[01]", &offset), LRB_ERR_UNKNOWN_NAME, "eps_max[01]",
           "only the canonical spelling eps_max[1] is found");
    check(&l, lrb_element2d_state_offset(p, "uy_J", &offset) == LRB_OK && offset == n2 + 4,
          "two-node 2-D record: uy_J after the bearing record");
    check(&l, lrb_element3d_state_offset(p, "rx_I", &offset) == LRB_OK && offset == n3 + 3,
          "two-node 3-D record: rx_I after the bearing record");
    expect(&l, lrb_state_variable(p, n2, &name, &unit, &descr, &offset),
           LRB_ERR_INVALID_ARGUMENT, "index", "state variable index out of range");
    expect(&l, lrb_state3d_variable(p, n3, &name, &unit, &descr, &offset),
           LRB_ERR_INVALID_ARGUMENT, "index", "3-D state variable index out of range");
    expect(&l, lrb_state3d_offset(p, "theta", &offset), LRB_ERR_UNKNOWN_NAME, "theta",
           "the 2-D tilt is not a 3-D state variable");
    expect(&l, lrb_state_offset(p, "nope", &offset), LRB_ERR_UNKNOWN_NAME, "nope",
           "unknown state variable");
    expect(&l, lrb_state_offset(NULL, "z", &offset), LRB_ERR_NULL_ARGUMENT, "`p`",
           "offset lookup without parameters");

    /* The strings are the handle's: the same pointers on every call, until it is freed. */
    lrb_state_variable(p, LRB_STATE_FIXED_LEN + 3, &name, &unit, &descr, &offset);
    again = name_at(p, LRB_STATE_FIXED_LEN + 3, lrb_state_variable);
    check(&l, name == again && strcmp(name, "eps_max[3]") == 0,
          "a name is built once and kept by the parameter handle");
    lrb_params_free(e);
    lrb_params_free(p);
    say(&l, "%d of %d checks failed\n", l.failures, l.checks);
    return l.failures;
}

/* ----------------------------------------------------------- protocols -- */

int ctest_basic_handle(const double *u, const double *w, size_t n, double *force,
                       double *tangent, double *state, uint32_t *flags) {
    lrb_params *p = thesis();
    lrb_element *e = NULL;
    lrb_status rc;
    size_t i, len;
    if (p == NULL) {
        return -1;
    }
    len = len_of(lrb_state_len, p);
    rc = lrb_element_new(p, &e);
    lrb_params_free(p); /* the element keeps its own reference */
    if (rc != LRB_OK) {
        return rc;
    }
    if (lrb_element_input_len(e) != LRB_BASIC_INPUT_LEN ||
        lrb_element_force_len(e) != LRB_BASIC_FORCE_LEN || lrb_element_state_len(e) != len) {
        lrb_element_free(e);
        return -2;
    }
    for (i = 0; i < n; i++) {
        double d[LRB_BASIC_INPUT_LEN];
        lrb_step_report rep;
        d[0] = u[i];
        d[1] = w[i];
        rep.dt_scale = 1.0;
        if ((rc = lrb_element_set_trial(e, d, LRB_BASIC_INPUT_LEN, 0.01, &rep)) != LRB_OK ||
            (rc = lrb_element_resisting_force(e, force + 3 * i, 3)) != LRB_OK ||
            (rc = lrb_element_tangent(e, tangent + 6 * i, 6)) != LRB_OK ||
            (rc = lrb_element_commit(e)) != LRB_OK ||
            (rc = lrb_element_committed_state(e, state + len * i, len)) != LRB_OK ||
            (rc = lrb_element_status(e)) != LRB_OK) {
            break;
        }
        flags[i] = rep.flags;
    }
    lrb_element_free(e);
    return rc;
}

int ctest_basic_kernel(const double *u, const double *w, size_t n, int in_place, double *force,
                       double *tangent, double *state, uint32_t *flags) {
    lrb_params *p = thesis();
    double *s0, *s1;
    lrb_status rc = LRB_OK;
    size_t i, len;
    if (p == NULL) {
        return -1;
    }
    len = len_of(lrb_state_len, p);
    s0 = doubles(len);
    s1 = doubles(len);
    rc = lrb_state_init(p, s0, len);
    for (i = 0; rc == LRB_OK && i < n; i++) {
        double d[2], f[3], t[6];
        lrb_step_report rep;
        rep.dt_scale = 1.0;
        if (i % 2 == 0 && !in_place) {
            /* A discarded trial (a host Newton iteration that is not accepted): the next
               trial from the same state0 must not depend on it. */
            d[0] = u[i] + 0.75;
            d[1] = w[i] * 1.01;
            rc = lrb_integrate(p, s0, s1, len, d, 0.01, LRB_TANGENT_CONSISTENT, f, t, &rep);
            if (rc != LRB_OK) {
                break;
            }
            rep.dt_scale = 1.0;
        }
        d[0] = u[i];
        d[1] = w[i];
        if (in_place) {
            rc = lrb_integrate_in_place(p, s0, len, d, 0.01, LRB_TANGENT_CONSISTENT,
                                        force + 3 * i, tangent + 6 * i, &rep);
        } else {
            rc = lrb_integrate(p, s0, s1, len, d, 0.01, LRB_TANGENT_CONSISTENT, force + 3 * i,
                               tangent + 6 * i, &rep);
            memcpy(s0, s1, len * sizeof(double)); /* commit */
        }
        memcpy(state + len * i, s0, len * sizeof(double));
        flags[i] = rep.flags;
    }
    free(s0);
    free(s1);
    lrb_params_free(p);
    return rc;
}

int ctest_2d_handle(double height, const double *ug, size_t n, double *force, double *stiffness,
                    double *state) {
    lrb_params *p = thesis();
    lrb_element *e = NULL;
    lrb_geometry2d g = vertical(height);
    lrb_status rc;
    size_t i, len;
    if (p == NULL) {
        return -1;
    }
    len = len_of(lrb_element2d_state_len, p);
    rc = lrb_element_new_2d(p, &g, &e);
    lrb_params_free(p);
    if (rc != LRB_OK) {
        return rc;
    }
    if (lrb_element_input_len(e) != LRB_FRAME2D_DOF || lrb_element_force_len(e) != 6 ||
        lrb_element_state_len(e) != len) {
        lrb_element_free(e);
        return -2;
    }
    for (i = 0; i < n; i++) {
        if ((rc = lrb_element_set_trial(e, ug + 6 * i, 6, 0.01, NULL)) != LRB_OK ||
            (rc = lrb_element_resisting_force(e, force + 6 * i, 6)) != LRB_OK ||
            (rc = lrb_element_tangent(e, stiffness + 36 * i, 36)) != LRB_OK ||
            (rc = lrb_element_commit(e)) != LRB_OK ||
            (rc = lrb_element_committed_state(e, state + len * i, len)) != LRB_OK) {
            break;
        }
    }
    lrb_element_free(e);
    return rc;
}

/* The 2-D protocol through lrb_integrate_2d (or its in-place variant) on two-node
   records (lrb_element2d_state_len: the bearing record, then the nodal displacements). */
int ctest_2d_kernel(double height, const double *ug, size_t n, int in_place, double *force,
                    double *stiffness, double *state) {
    lrb_params *p = thesis();
    lrb_geometry2d g = vertical(height);
    double *s0, *s1;
    lrb_status rc;
    size_t i, len;
    if (p == NULL) {
        return -1;
    }
    len = len_of(lrb_element2d_state_len, p);
    s0 = doubles(len);
    s1 = doubles(len);
    rc = lrb_element2d_state_init(p, s0, len);
    for (i = 0; rc == LRB_OK && i < n; i++) {
        lrb_step_report rep;
        rep.dt_scale = 2.0;
        if (in_place) {
            rc = lrb_integrate_2d_in_place(p, &g, s0, len, ug + 6 * i, 0.01,
                                           LRB_TANGENT_CONSISTENT, force + 6 * i,
                                           stiffness + 36 * i, &rep);
        } else {
            rc = lrb_integrate_2d(p, &g, s0, s1, len, ug + 6 * i, 0.01, LRB_TANGENT_CONSISTENT,
                                  force + 6 * i, stiffness + 36 * i, &rep);
            memcpy(s0, s1, len * sizeof(double));
        }
        if (rc == LRB_OK && rep.dt_scale > 2.0) {
            rc = -3; /* dt_scale may only be lowered */
        }
        memcpy(state + len * i, s0, len * sizeof(double));
    }
    free(s0);
    free(s1);
    lrb_params_free(p);
    return rc;
}

/* ------------------------------------------------------------------ 3-D -- */

#define DOF3 LRB_FRAME3D_DOF
#define TAN3 LRB_FRAME3D_TANGENT_LEN

/* A vertical 3-D bearing: node I at the origin, node J at (0, 0, height), local x along
   global Z, default local y (global Y), so local z = -global X. */
static lrb_geometry3d vertical3d(double height) {
    lrb_geometry3d g;
    int i;
    for (i = 0; i < 3; i++) {
        g.node_i[i] = 0.0;
        g.node_j[i] = 0.0;
        g.orientation[i] = 0.0;
        g.local_y[i] = 0.0;
    }
    g.node_j[2] = height;
    g.shear_distance = 0.5;
    g.rotational_stiffness = -1.0; /* default k_theta */
    g.torsional_stiffness = -1.0;  /* default G0 J / Tr */
    return g;
}

static lrb_status new_3d(double height, lrb_element **e) {
    lrb_params *p = thesis();
    lrb_geometry3d g = vertical3d(height);
    lrb_status rc;
    if (p == NULL) {
        return -1;
    }
    rc = lrb_element_new_3d(p, &g, e);
    lrb_params_free(p); /* the element keeps its own reference */
    return rc;
}

/* The 3-D protocol through the handle API: per step the global force (12), the global
   stiffness (144, column-major) and the committed record (lrb_element3d_state_len: the
   bearing record, then the nodal displacements). */
int ctest_3d_handle(double height, const double *ug, size_t n, double *force, double *stiffness,
                    double *state) {
    lrb_element *e = NULL;
    lrb_status rc = new_3d(height, &e);
    lrb_params *p = thesis();
    size_t i, len = len_of(lrb_element3d_state_len, p);
    lrb_params_free(p);
    if (rc != LRB_OK) {
        return rc;
    }
    if (lrb_element_input_len(e) != DOF3 || lrb_element_force_len(e) != DOF3 || len == 0 ||
        lrb_element_state_len(e) != len) {
        lrb_element_free(e);
        return -2;
    }
    for (i = 0; i < n; i++) {
        lrb_step_report rep;
        rep.dt_scale = 1.0;
        if (i % 3 == 1) {
            /* A discarded trial, then a revert: the next trial must not depend on it. */
            double other[DOF3];
            memcpy(other, ug + DOF3 * i, sizeof other);
            other[6] += 3.0;
            other[7] -= 2.0;
            if ((rc = lrb_element_set_trial(e, other, DOF3, 0.01, &rep)) != LRB_OK ||
                (rc = lrb_element_revert_to_last_commit(e)) != LRB_OK) {
                break;
            }
            rep.dt_scale = 1.0;
        }
        if ((rc = lrb_element_set_trial(e, ug + DOF3 * i, DOF3, 0.01, &rep)) != LRB_OK ||
            (rc = lrb_element_resisting_force(e, force + DOF3 * i, DOF3)) != LRB_OK ||
            (rc = lrb_element_tangent(e, stiffness + TAN3 * i, TAN3)) != LRB_OK ||
            (rc = lrb_element_commit(e)) != LRB_OK ||
            (rc = lrb_element_committed_state(e, state + len * i, len)) != LRB_OK ||
            (rc = lrb_element_status(e)) != LRB_OK) {
            break;
        }
        if (rep.local_iterations == 0 && rep.substeps == 0) {
            rc = -3; /* the report was not written */
            break;
        }
    }
    lrb_element_free(e);
    return rc;
}

/* The 3-D protocol through the stateless kernel (lrb_integrate_3d, or its in-place
   variant) on two-node records: per step the global force (12), the global stiffness
   (144) and the committed record (lrb_element3d_state_len). */
int ctest_3d_kernel(double height, const double *ug, size_t n, int in_place, double *force,
                    double *stiffness, double *state) {
    lrb_params *p = thesis();
    lrb_geometry3d g = vertical3d(height);
    double *s0, *s1;
    lrb_status rc;
    size_t i, len;
    if (p == NULL) {
        return -1;
    }
    len = len_of(lrb_element3d_state_len, p);
    s0 = doubles(len);
    s1 = doubles(len);
    rc = lrb_element3d_state_init(p, s0, len);
    for (i = 0; rc == LRB_OK && i < n; i++) {
        lrb_step_report rep;
        rep.dt_scale = 2.0;
        if (in_place) {
            rc = lrb_integrate_3d_in_place(p, &g, s0, len, ug + DOF3 * i, 0.01,
                                           LRB_TANGENT_CONSISTENT, force + DOF3 * i,
                                           stiffness + TAN3 * i, &rep);
        } else {
            rc = lrb_integrate_3d(p, &g, s0, s1, len, ug + DOF3 * i, 0.01,
                                  LRB_TANGENT_CONSISTENT, force + DOF3 * i, stiffness + TAN3 * i,
                                  &rep);
            memcpy(s0, s1, len * sizeof(double));
        }
        if (rc == LRB_OK && rep.dt_scale > 2.0) {
            rc = -3; /* dt_scale may only be lowered */
        }
        memcpy(state + len * i, s0, len * sizeof(double));
    }
    free(s0);
    free(s1);
    lrb_params_free(p);
    return rc;
}

/* Restart of a 3-D element: export the committed state at `split`, import it into a
   fresh element, continue both; count the differences (forces, stiffness, states). */
int ctest_3d_restart(double height, const double *ug, size_t n, size_t split) {
    lrb_element *a = NULL, *b = NULL;
    double *s, *sa, *sb, fa[DOF3], fb[DOF3];
    static double ka[TAN3], kb[TAN3];
    int bad = 0;
    size_t i, len;
    if (new_3d(height, &a) != LRB_OK || new_3d(height, &b) != LRB_OK) {
        return 1000;
    }
    len = lrb_element_state_len(a);
    s = doubles(len);
    sa = doubles(len);
    sb = doubles(len);
    for (i = 0; i < n; i++) {
        if (i == split) {
            if (lrb_element_committed_state(a, s, len) != LRB_OK ||
                lrb_element_set_committed_state(b, s, len) != LRB_OK ||
                lrb_element_committed_state(b, sb, len) != LRB_OK || !same(s, sb, len)) {
                bad += 100;
            }
        }
        if (lrb_element_set_trial(a, ug + DOF3 * i, DOF3, 0.0, NULL) != LRB_OK ||
            lrb_element_commit(a) != LRB_OK) {
            bad += 1000;
            break;
        }
        if (i < split) {
            continue;
        }
        if (lrb_element_set_trial(b, ug + DOF3 * i, DOF3, 0.0, NULL) != LRB_OK ||
            lrb_element_commit(b) != LRB_OK) {
            bad += 1000;
            break;
        }
        lrb_element_resisting_force(a, fa, DOF3);
        lrb_element_resisting_force(b, fb, DOF3);
        lrb_element_tangent(a, ka, TAN3);
        lrb_element_tangent(b, kb, TAN3);
        lrb_element_committed_state(a, sa, len);
        lrb_element_committed_state(b, sb, len);
        bad += !same(fa, fb, DOF3) + !same(ka, kb, TAN3) + !same(sa, sb, len);
    }
    free(s);
    free(sa);
    free(sb);
    lrb_element_free(a);
    lrb_element_free(b);
    return bad;
}

/* Responses of a 3-D element after one trial `ug` (committed): name -> values, written
   one after another into `out` (at most `out_len` doubles); `lens[k]` gets the length of
   response k. Returns 0 or the failing status. */
int ctest_3d_responses(double height, const double *ug, const char *const *names, size_t count,
                       double *out, size_t out_len, size_t *lens) {
    lrb_element *e = NULL;
    lrb_status rc = new_3d(height, &e);
    size_t k, used = 0;
    if (rc != LRB_OK) {
        return rc;
    }
    if ((rc = lrb_element_set_trial(e, ug, DOF3, 0.0, NULL)) != LRB_OK ||
        (rc = lrb_element_commit(e)) != LRB_OK) {
        lrb_element_free(e);
        return rc;
    }
    for (k = 0; k < count; k++) {
        size_t n = 0, written = 0;
        int id = lrb_response_id(names[k]);
        if (id < 0) {
            rc = -10;
            break;
        }
        if ((rc = lrb_element_response_len(e, id, &n)) != LRB_OK) {
            break;
        }
        if (used + n > out_len) {
            rc = -11;
            break;
        }
        if ((rc = lrb_element_response(e, id, out + used, n, &written)) != LRB_OK) {
            break;
        }
        if (written != n) {
            rc = -12;
            break;
        }
        lens[k] = n;
        used += n;
    }
    lrb_element_free(e);
    return rc;
}

/* Every bad-input case of the 3-D handle. Returns the number of failed checks. */
int ctest_3d_bad_inputs(char *buf, size_t len) {
    log_t l = {0};
    lrb_params *p = thesis();
    lrb_element *e = NULL, *e2 = NULL;
    lrb_geometry3d g = vertical3d(117.0);
    double ug[DOF3], f[DOF3], *s_before, *s_after, *s, nan, inf, axial;
    static double k[TAN3], k_before[TAN3], f_before[DOF3];
    char needs[64];
    lrb_step_report rep;
    lrb_status rc;
    size_t i, written, el3, len2;
    l.buf = buf;
    l.len = len;
    nan = strtod("nan", NULL);
    inf = strtod("inf", NULL);
    if (p == NULL) {
        return 1;
    }
    el3 = len_of(lrb_element3d_state_len, p);
    len2 = len_of(lrb_state_len, p);
    snprintf(needs, sizeof needs, "needs %u", (unsigned)el3);
    s_before = doubles(el3);
    s_after = doubles(el3);
    s = doubles(el3 + 1);
    for (i = 0; i < DOF3; i++) {
        ug[i] = 0.0;
    }
    ug[7] = 20.0;  /* node J: 20 mm along global Y (local y) */
    ug[8] = -0.9;  /* and 0.9 mm down (shortening) */

    /* Construction. */
    expect(&l, lrb_element_new_3d(NULL, &g, &e), LRB_ERR_NULL_ARGUMENT, "`params`",
           "3-D new NULL params");
    expect(&l, lrb_element_new_3d(p, NULL, &e), LRB_ERR_NULL_ARGUMENT, "`geometry`",
           "3-D new NULL geometry");
    expect(&l, lrb_element_new_3d(p, &g, NULL), LRB_ERR_NULL_ARGUMENT, "`out`",
           "3-D new NULL out");
    g.node_j[2] = 0.0;
    expect(&l, lrb_element_new_3d(p, &g, &e), LRB_ERR_INVALID_ARGUMENT, "geometry.orientation",
           "3-D coincident nodes without an orientation");
    g = vertical3d(117.0);
    g.local_y[2] = 1.0;
    expect(&l, lrb_element_new_3d(p, &g, &e), LRB_ERR_INVALID_ARGUMENT, "geometry.local_y",
           "3-D local_y parallel to local x");
    g = vertical3d(117.0);
    g.shear_distance = -0.5;
    expect(&l, lrb_element_new_3d(p, &g, &e), LRB_ERR_INVALID_ARGUMENT,
           "geometry.shear_distance", "3-D shear distance out of range");
    g = vertical3d(117.0);
    g.node_i[1] = nan;
    expect(&l, lrb_element_new_3d(p, &g, &e), LRB_ERR_NON_FINITE, "geometry.node_i",
           "3-D NaN node coordinate");
    g = vertical3d(117.0);
    g.torsional_stiffness = inf;
    expect(&l, lrb_element_new_3d(p, &g, &e), LRB_ERR_NON_FINITE,
           "geometry.torsional_stiffness", "3-D infinite torsional stiffness");
    check(&l, e == NULL, "no element was handed out by the failed calls");
    g = vertical3d(117.0);
    expect(&l, lrb_element_new_3d(p, &g, &e), LRB_OK, NULL, "3-D new");
    check(&l, lrb_element_state_len(e) == el3,
          "3-D handle record: lrb_element3d_state_len of its parameters");

    /* Trials. */
    expect(&l, lrb_element_set_trial(e, ug, 6, 0.0, NULL), LRB_ERR_BAD_LENGTH, "3-D",
           "3-D set_trial with 6 inputs");
    expect(&l, lrb_element_set_trial(e, NULL, DOF3, 0.0, NULL), LRB_ERR_NULL_ARGUMENT,
           "`input`", "3-D set_trial NULL input");
    ug[10] = nan;
    expect(&l, lrb_element_set_trial(e, ug, DOF3, 0.0, NULL), LRB_ERR_NON_FINITE,
           "input[10] (ry_J)", "3-D set_trial NaN rotation");
    ug[10] = 0.0;
    expect(&l, lrb_element_set_trial(e, ug, DOF3, -1.0, NULL), LRB_ERR_INVALID_ARGUMENT, "`dt`",
           "3-D set_trial negative dt");
    expect(&l, lrb_element_set_trial(e, ug, DOF3, 0.0, NULL), LRB_OK, NULL, "3-D set_trial");
    expect(&l, lrb_element_commit(e), LRB_OK, NULL, "3-D commit");
    lrb_element_committed_state(e, s_before, el3);
    lrb_element_resisting_force(e, f_before, DOF3);
    lrb_element_tangent(e, k_before, TAN3);

    /* A failed state determination: 100 m sideways and 1 m of uplift, outside the
       model's range (docs/reliability.md section 2): not recoverable, dt_scale 0.5. */
    ug[6] = 1.0e5;
    ug[8] = 1000.0;
    rep.dt_scale = 1.0;
    rc = lrb_element_set_trial(e, ug, DOF3, 0.01, &rep);
    check(&l, rc == LRB_ERR_OUT_OF_RANGE && !lrb_status_is_recoverable(rc) && rep.dt_scale == 0.5,
          "3-D set_trial: out of range, not recoverable, dt_scale 0.5");
    check(&l, lrb_element_status(e) == rc, "3-D sticky status holds the failure");
    expect(&l, lrb_element_commit(e), LRB_ERR_TRIAL_FAILED, "set_trial failed",
           "3-D commit refused after a failed trial");
    lrb_element_committed_state(e, s_after, el3);
    lrb_element_resisting_force(e, f, DOF3);
    lrb_element_tangent(e, k, TAN3);
    check(&l, same(s_before, s_after, el3) && same(f, f_before, DOF3) && same(k, k_before, TAN3),
          "3-D: committed state, force and tangent unchanged by the failed trial");
    expect(&l, lrb_element_revert_to_last_commit(e), LRB_OK, NULL, "3-D revert");
    check(&l, lrb_element_status(e) == LRB_OK, "3-D revert clears the sticky status");
    ug[6] = 0.0;
    ug[8] = -0.9;

    /* Output lengths. */
    expect(&l, lrb_element_resisting_force(e, f, 6), LRB_ERR_BAD_LENGTH, "needs 12",
           "3-D resisting_force with 6");
    expect(&l, lrb_element_tangent(e, k, 36), LRB_ERR_BAD_LENGTH, "needs 144",
           "3-D tangent with 36");
    expect(&l, lrb_element_initial_tangent(e, k, 143), LRB_ERR_BAD_LENGTH, "needs 144",
           "3-D initial tangent with 143");
    expect(&l, lrb_element_committed_state(e, s, len2), LRB_ERR_BAD_LENGTH, needs,
           "3-D committed state with the 2-D length");
    expect(&l, lrb_element_committed_state(e, NULL, el3), LRB_ERR_NULL_ARGUMENT, "`state`",
           "3-D committed state NULL");

    /* Import. */
    memcpy(s, s_before, el3 * sizeof(double));
    expect(&l, lrb_element_set_committed_state(e, s, len2), LRB_ERR_BAD_LENGTH, needs,
           "3-D import with the 2-D length");
    s[13] = nan;
    expect(&l, lrb_element_set_committed_state(e, s, el3), LRB_ERR_NON_FINITE, "state[13] (z_y)",
           "3-D import NaN z_y");
    s[13] = s_before[13];
    s[7] = 1.0;
    s[8] = 1.3; /* |phi| = 1.64 > pi/2 */
    expect(&l, lrb_element_set_committed_state(e, s, el3), LRB_ERR_INVALID_STATE, "phi",
           "3-D import tilt out of range");
    s[7] = s_before[7];
    s[8] = s_before[8];
    s[LRB_STATE3D_FIXED_LEN + 5] = 0.25; /* a memory that eps_max_peak does not show */
    expect(&l, lrb_element_set_committed_state(e, s, el3), LRB_ERR_INVALID_STATE, "eps_max_peak",
           "3-D import of an inconsistent spring memory");
    lrb_element_committed_state(e, s_after, el3);
    check(&l, same(s_before, s_after, el3), "3-D element unchanged by the rejected imports");
    expect(&l, lrb_element_set_committed_state(e, s_before, el3), LRB_OK, NULL, "3-D import");
    lrb_element_committed_state(e, s_after, el3);
    check(&l, same(s_before, s_after, el3), "3-D import round-trips the record bit for bit");

    /* Responses. */
    expect(&l, lrb_element_response(e, lrb_response_id("z"), f, 1, &written), LRB_ERR_BAD_LENGTH,
           "needs 2", "3-D z response into 1 double");
    expect(&l, lrb_element_response(e, lrb_response_id("P"), &axial, 1, &written), LRB_OK, NULL,
           "3-D P");
    expect(&l, lrb_element_response(e, lrb_response_id("basicForce"), f, DOF3, &written), LRB_OK,
           NULL, "3-D basicForce");
    check(&l, written == 6 && f[0] == -axial && axial > 0.0,
          "3-D basicForce has 6 values, N = -P (compression)");
    expect(&l, lrb_element_response(e, 999, f, DOF3, &written), LRB_ERR_UNKNOWN_ENUM, "`id` = 999",
           "3-D unknown response id");

    /* Poisoning. */
    expect(&l, lrb_element_debug_panic(e), LRB_ERR_PANIC, "deliberate panic",
           "3-D panic inside an element call");
    expect(&l, lrb_element_set_trial(e, ug, DOF3, 0.0, NULL), LRB_ERR_POISONED, "poisoned",
           "3-D set_trial on a poisoned element");
    expect(&l, lrb_element_revert_to_start(e), LRB_OK, NULL, "3-D revert to start clears it");
    lrb_element_committed_state(e, s_after, el3);
    expect(&l, lrb_element_new_3d(p, &g, &e2), LRB_OK, NULL, "3-D second element");
    lrb_element_committed_state(e2, s, el3);
    check(&l, same(s, s_after, el3), "3-D revert to start gives the virgin record");
    lrb_element3d_state_init(p, s, el3);
    check(&l, same(s, s_after, el3),
          "the virgin handle record is lrb_element3d_state_init's");
    lrb_element_free(e2);
    lrb_element_free(e);
    lrb_params_free(p);
    free(s_before);
    free(s_after);
    free(s);
    say(&l, "%d of %d checks failed\n", l.failures, l.checks);
    return l.failures;
}

/* Export the committed state at `split`, import it into a fresh element made from the
   preset's TOML text, continue both; count the differences. */
int ctest_restart(const char *toml, const double *u, const double *w, size_t n, size_t split) {
    lrb_params *p = thesis(), *q = NULL;
    lrb_element *a = NULL, *b = NULL;
    double *s, *sa, *sb;
    int bad = 0;
    size_t i, len;
    if (p == NULL || lrb_params_from_toml(toml, strlen(toml), &q) != LRB_OK ||
        lrb_element_new(p, &a) != LRB_OK || lrb_element_new(q, &b) != LRB_OK) {
        return 1000;
    }
    len = len_of(lrb_state_len, p);
    s = doubles(len);
    sa = doubles(len);
    sb = doubles(len);
    for (i = 0; i < n; i++) {
        double d[2], fa[3], fb[3], ta[6], tb[6];
        d[0] = u[i];
        d[1] = w[i];
        if (i == split) {
            if (lrb_element_committed_state(a, s, len) != LRB_OK ||
                lrb_element_set_committed_state(b, s, len) != LRB_OK ||
                lrb_element_committed_state(b, sb, len) != LRB_OK || !same(s, sb, len)) {
                bad += 100;
            }
        }
        if (lrb_element_set_trial(a, d, 2, 0.0, NULL) != LRB_OK ||
            lrb_element_commit(a) != LRB_OK) {
            bad += 1000;
            break;
        }
        if (i < split) {
            continue;
        }
        if (lrb_element_set_trial(b, d, 2, 0.0, NULL) != LRB_OK ||
            lrb_element_commit(b) != LRB_OK) {
            bad += 1000;
            break;
        }
        lrb_element_resisting_force(a, fa, 3);
        lrb_element_resisting_force(b, fb, 3);
        lrb_element_tangent(a, ta, 6);
        lrb_element_tangent(b, tb, 6);
        lrb_element_committed_state(a, sa, len);
        lrb_element_committed_state(b, sb, len);
        bad += !same(fa, fb, 3) + !same(ta, tb, 6) + !same(sa, sb, len);
    }
    free(s);
    free(sa);
    free(sb);
    lrb_element_free(a);
    lrb_element_free(b);
    lrb_params_free(p);
    lrb_params_free(q);
    return bad;
}

/* One basic kernel trial from the virgin state: force (3) and trial record (len) of it. */
static lrb_status virgin_trial(const lrb_params *p, double u, double w, double *f, double *s1,
                               size_t len, lrb_step_report *rep) {
    double *s0 = doubles(len), t[6], d[2];
    lrb_status rc = lrb_state_init(p, s0, len);
    d[0] = u;
    d[1] = w;
    rep->dt_scale = 1.0;
    if (rc == LRB_OK) {
        rc = lrb_integrate(p, s0, s1, len, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, rep);
    }
    free(s0);
    return rc;
}

/* TOML, JSON and flat-array parameters give the same element as the preset (the flat
   array to round-off); the flat array carries no tension law, so past cavitation it is
   the schema's default one. */
int ctest_params(const char *toml, const char *json, char *buf, size_t len) {
    log_t l = {0};
    lrb_params *ps[4] = {NULL, NULL, NULL, NULL};
    double values[LRB_PARAM_VALUES_LEN], back[LRB_PARAM_VALUES_LEN];
    double ref_force[3], ref_tension[3], *ref_state, *s1;
    size_t n;
    int k;
    lrb_bearing_info info;
    l.buf = buf;
    l.len = len;
    expect(&l, lrb_params_preset("thesis-lrb", &ps[0]), LRB_OK, NULL, "preset");
    expect(&l, lrb_params_from_toml(toml, strlen(toml), &ps[1]), LRB_OK, NULL, "from TOML");
    expect(&l, lrb_params_from_json(json, strlen(json), &ps[2]), LRB_OK, NULL, "from JSON");
    expect(&l, lrb_params_to_values(ps[0], values, LRB_PARAM_VALUES_LEN), LRB_OK, NULL,
           "to values");
    expect(&l, lrb_params_from_values(values, LRB_PARAM_VALUES_LEN, &ps[3]), LRB_OK, NULL,
           "from values");
    expect(&l, lrb_params_to_values(ps[3], back, LRB_PARAM_VALUES_LEN), LRB_OK, NULL,
           "values round trip");
    check(&l, same(values, back, LRB_PARAM_VALUES_LEN), "flat values round-trip bit for bit");
    check(&l, values[6] == LRB_SHAPE_FACTOR_LEAD_FILLED && values[12] == 0.4,
          "flat values: lead-filled shape factor rule, lead stiffness 0.4");
    expect(&l, lrb_params_info(ps[0], &info), LRB_OK, NULL, "info");
    check(&l, info.height == 117.0 && info.rubber_thickness == 60.0 &&
                  fabs(info.characteristic_strength - 4.95) < 1e-12,
          "info: H = 117 mm, Tr = 60 mm, Qd = 4.95 kN");
    n = len_of(lrb_state_len, ps[0]);
    ref_state = doubles(n);
    s1 = doubles(n);
    for (k = 0; k < 4; k++) {
        double f[3];
        lrb_step_report rep;
        if (ps[k] == NULL) {
            continue;
        }
        check(&l, len_of(lrb_state_len, ps[k]) == n, "same record length as the preset");
        expect(&l, virgin_trial(ps[k], 30.0, 0.9, f, s1, n, &rep), LRB_OK, NULL,
               "compression trial with these parameters");
        if (k == 0) {
            memcpy(ref_force, f, sizeof f);
            memcpy(ref_state, s1, n * sizeof(double));
        } else if (k < 3) {
            check(&l, same(f, ref_force, 3) && same(s1, ref_state, n),
                  "same forces and state as the preset in compression");
        } else {
            /* the flat values take the schema's default tension law, the presets' (plateau,
               no damage: docs/theory.md section 4): the preset's bits */
            check(&l, same(f, ref_force, 3) && same(s1, ref_state, n),
                  "flat values: the preset's forces and state in compression, bit for bit");
        }
        /* 3 mm of uplift: every spring cavitates. */
        expect(&l, virgin_trial(ps[k], 0.0, -3.0, f, s1, n, &rep), LRB_OK, NULL,
               "tension trial with these parameters");
        if (k == 0) {
            memcpy(ref_tension, f, sizeof f);
        } else if (k < 3) {
            check(&l, same(f, ref_tension, 3), "TOML and JSON: the preset's tension law");
        } else {
            check(&l, same(f, ref_tension, 3),
                  "flat values: the preset's tension law (the schema's default), bit for bit");
        }
    }
    free(ref_state);
    free(s1);
    for (k = 0; k < 4; k++) {
        lrb_params_free(ps[k]);
    }
    return l.failures;
}

#define SENTINEL 12345.678

static void fill(double *a, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) {
        a[i] = SENTINEL;
    }
}

static int untouched(const double *a, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) {
        if (a[i] != SENTINEL) {
            return 0;
        }
    }
    return 1;
}

/* ---------------------------------------------------------------- tension -- */

/* A kernel step into tension and out again: the bearing pulled 3 mm up cavitates, the
   report says so, P is the cavitation capacity -Ab*sigma_c, and the springs' memory is
   carried into the next committed step; failed calls leave state0 alone. */
int ctest_tension(char *buf, size_t len) {
    log_t l = {0};
    lrb_params *p = preset("thesis-elastomeric");
    double values[LRB_PARAM_VALUES_LEN], *s0, *s1, *s_before, d[2], f[3], t[6], capacity;
    double peak, eps0;
    lrb_bearing_info info;
    lrb_step_report rep;
    lrb_status rc;
    size_t n, i, off_peak, off_eps0, off_first;
    char msg[160], want[96];
    int all_cavitated = 1;
    l.buf = buf;
    l.len = len;
    if (p == NULL || lrb_params_to_values(p, values, LRB_PARAM_VALUES_LEN) != LRB_OK ||
        lrb_params_info(p, &info) != LRB_OK) {
        return 1;
    }
    n = len_of(lrb_state_len, p);
    s0 = doubles(n);
    s1 = doubles(n + 1);
    s_before = doubles(n);
    lrb_state_init(p, s0, n);
    memcpy(s_before, s0, n * sizeof(double));
    lrb_state_offset(p, "eps_max_peak", &off_peak);
    lrb_state_offset(p, "eps0", &off_eps0);
    lrb_state_offset(p, "eps_max[0]", &off_first);
    /* sigma_c = 3 G0 when rubber.cavitation_stress is absent (flat value 9 is 0). */
    check(&l, values[9] == 0.0, "the preset's cavitation stress is the default 3 G0");
    capacity = info.bonded_area * 3.0 * values[5];

    /* A wrong record length is refused, naming the length needed and its query. */
    d[0] = 0.0;
    d[1] = -3.0;
    rep.dt_scale = 1.0;
    snprintf(want, sizeof want, "expected %u", (unsigned)n);
    rc = lrb_integrate(p, s0, s1, n - 1, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep);
    expect(&l, rc, LRB_ERR_BAD_LENGTH, want, "state_len one short");
    last_message(msg, sizeof msg);
    check(&l, strstr(msg, "`state_len`") != NULL && strstr(msg, "lrb_state_len") != NULL,
          "the message names the argument and the length query");
    expect(&l, lrb_integrate(p, s0, s1, LRB_STATE_FIXED_LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f,
                             t, &rep),
           LRB_ERR_BAD_LENGTH, want, "state_len of the fixed part only");
    expect(&l, lrb_integrate_in_place(p, s0, n + 1, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_BAD_LENGTH, want, "in place: state_len one long");
    check(&l, same(s0, s_before, n), "state0 unchanged after the refused lengths");

    /* 3 mm of uplift: tension, every spring cavitated, P = -Ab sigma_c. */
    rep.dt_scale = 1.0;
    expect(&l, lrb_integrate(p, s0, s1, n, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep), LRB_OK,
           NULL, "kernel step to w = -3 mm");
    say(&l, "     P = %.12g kN, -Ab sigma_c = %.12g kN, limits = %u, flags = %u\n", f[1],
        -capacity, rep.limits, rep.flags);
    check(&l, (rep.limits & LRB_LIMIT_TENSION) && (rep.limits & LRB_LIMIT_CAVITATION),
          "report.limits: tension and cavitation");
    check(&l, !(rep.limits & LRB_LIMIT_SHEAR_RUPTURE) && !(rep.limits & LRB_LIMIT_PAST_CRITICAL),
          "report.limits: no shear rupture, not past the critical point");
    check(&l, (rep.flags & LRB_FLAG_CAVITATED) != 0, "report.flags: cavitated");
    check(&l, fabs(f[1] + capacity) <= 1e-9 * capacity, "P = -Ab sigma_c (plateau envelope)");
    check(&l, fabs(f[0]) < 1e-9 && fabs(f[2]) < 1e-6, "no shear, no moment at u = 0");
    check(&l, same(s0, s_before, n), "state0 not written by the successful call");
    eps0 = s1[off_eps0];
    peak = s1[off_peak];
    for (i = off_first; i < n; i++) {
        all_cavitated = all_cavitated && s1[i] > 0.0 && s1[i] <= peak;
    }
    check(&l, eps0 > 0.0 && peak > 0.0 && all_cavitated,
          "trial record: eps0 > 0, every spring remembers its strain, eps_max_peak the largest");
    check(&l, fabs(peak - eps0) <= 1e-12 * peak, "uniform uplift: the peak is eps0");

    /* Commit and push back into compression: the memory stays, the tension goes. */
    memcpy(s0, s1, n * sizeof(double));
    memcpy(s_before, s0, n * sizeof(double));
    d[1] = 0.5;
    rep.dt_scale = 1.0;
    expect(&l, lrb_integrate(p, s0, s1, n, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep), LRB_OK,
           NULL, "kernel step back to w = 0.5 mm");
    check(&l, f[1] > 0.0 && !(rep.limits & LRB_LIMIT_TENSION), "compression again: no tension");
    check(&l, s1[off_peak] == peak && s1[off_first] == s0[off_first],
          "the springs' memory is carried into the new trial");

    /* Failed calls leave state0 alone: a failed step (out of the model's range) ... */
    d[0] = 1.0e5;
    d[1] = -1000.0;
    rep.dt_scale = 1.5;
    fill(f, 3);
    rc = lrb_integrate(p, s0, s1, n, d, 0.01, LRB_TANGENT_CONSISTENT, f, t, &rep);
    check(&l, rc == LRB_ERR_OUT_OF_RANGE && !lrb_status_is_recoverable(rc) && rep.dt_scale == 0.5,
          "100 m sideways, 1 m up: out of range, not recoverable, dt_scale 0.5");
    check(&l, same(s0, s_before, n) && untouched(f, 3),
          "state0 and the force unchanged after the failed step");
    rc = lrb_integrate_in_place(p, s0, n, d, 0.01, LRB_TANGENT_CONSISTENT, f, t, &rep);
    check(&l, rc == LRB_ERR_OUT_OF_RANGE && same(s0, s_before, n),
          "in place: the committed record unchanged after the failed step");
    /* ... and a committed record whose memory is inconsistent. */
    d[0] = 0.0;
    d[1] = 0.5;
    s0[off_peak] = 0.5 * peak;
    memcpy(s_before, s0, n * sizeof(double));
    rep.dt_scale = 1.0;
    expect(&l, lrb_integrate(p, s0, s1, n, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_INVALID_STATE, "eps_max_peak", "state0 whose eps_max_peak is not its peak");
    check(&l, same(s0, s_before, n), "state0 unchanged after the refused record");
    s0[off_peak] = peak;
    s0[off_first] = strtod("nan", NULL);
    snprintf(want, sizeof want, "state0[%u] (eps_max[0])", (unsigned)off_first);
    expect(&l, lrb_integrate(p, s0, s1, n, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NON_FINITE, want, "NaN in the springs' memory of state0");
    free(s0);
    free(s1);
    free(s_before);
    lrb_params_free(p);
    say(&l, "%d of %d checks failed\n", l.failures, l.checks);
    return l.failures;
}

/* ------------------------------------------------------------- bad input -- */

static const char *BAD_TOML_ALPHA =
    "[geometry]\nouter_diameter = 152.0\ninner_diameter = 30.0\nrubber_layer_thickness = 3.0\n"
    "rubber_layers = 20\nshim_thickness = 3.0\n[rubber]\nshear_modulus = 0.00108\n"
    "shape_factor = \"lead-filled\"\n[lead]\nstiffness = 0.4\nalpha = 1.5\n"
    "yield_displacement = 12.5\n";

/* Plausibility warnings: none for the preset; G0 = 0.4 in a kN-mm-s text (MPa written
   where kN/mm^2 is wanted) is one warning naming the field and the slip; strict = true
   refuses it; outputs are written only on success. */
static const char *SLIP_TOML =
    "[geometry]\nouter_diameter = 152.0\ninner_diameter = 30.0\nrubber_layer_thickness = 3.0\n"
    "rubber_layers = 20\nshim_thickness = 3.0\n[rubber]\nshear_modulus = 0.4\n"
    "shape_factor = \"hole-free\"\n";
static const char *STRICT_SLIP_TOML =
    "strict = true\n[geometry]\nouter_diameter = 152.0\ninner_diameter = 30.0\n"
    "rubber_layer_thickness = 3.0\nrubber_layers = 20\nshim_thickness = 3.0\n[rubber]\n"
    "shear_modulus = 0.4\nshape_factor = \"hole-free\"\n";

static void warning_checks(log_t *l, const lrb_params *preset) {
    lrb_params *q = NULL;
    size_t count = 99;
    const char *text = NULL, *before;
    expect(l, lrb_params_warning_count(preset, &count), LRB_OK, NULL, "warning_count of a preset");
    check(l, count == 0, "a preset has no plausibility warnings");
    expect(l, lrb_params_warning(preset, 0, &text), LRB_ERR_INVALID_ARGUMENT, "index",
           "warning 0 of a preset is out of range");
    check(l, text == NULL, "no warning text written on failure");
    expect(l, lrb_params_from_toml(SLIP_TOML, strlen(SLIP_TOML), &q), LRB_OK, NULL,
           "G0 = 0.4 kN/mm^2 is accepted (a warning, not an error)");
    if (q == NULL) {
        return;
    }
    expect(l, lrb_params_warning_count(q, &count), LRB_OK, NULL, "warning_count of the slip");
    check(l, count == 1, "G0 = 0.4 kN/mm^2 gives one warning");
    expect(l, lrb_params_warning(q, 0, &text), LRB_OK, NULL, "warning 0 of the slip");
    check(l, text != NULL && strstr(text, "rubber.shear_modulus = 0.4 kN/mm") == text,
          "the warning names the field and the value as written");
    check(l, text != NULL && strstr(text, "400 MPa") != NULL, "the warning gives the SI value");
    check(l, text != NULL && strstr(text, "did you write MPa?") != NULL,
          "the warning names the likely slip");
    before = text;
    expect(l, lrb_params_warning(q, 1, &text), LRB_ERR_INVALID_ARGUMENT, "index",
           "warning 1 of one is out of range");
    check(l, text == before, "text untouched on failure");
    expect(l, lrb_params_warning_count(NULL, &count), LRB_ERR_NULL_ARGUMENT, "`p`",
           "warning_count NULL handle");
    expect(l, lrb_params_warning_count(q, NULL), LRB_ERR_NULL_ARGUMENT, "`count`",
           "warning_count NULL out");
    expect(l, lrb_params_warning(q, 0, NULL), LRB_ERR_NULL_ARGUMENT, "`text`",
           "warning NULL out");
    check(l, count == 1, "count untouched on failure");
    lrb_params_free(q);
    q = NULL;
    expect(l, lrb_params_from_toml(STRICT_SLIP_TOML, strlen(STRICT_SLIP_TOML), &q),
           LRB_ERR_INVALID_PARAMS, "rubber.shear_modulus", "strict = true refuses the slip");
    check(l, q == NULL, "no handle on failure");
}

int ctest_bad_inputs(char *buf, size_t len) {
    log_t l = {0};
    lrb_params *p = thesis(), *q = NULL;
    lrb_element *e = NULL, *e2 = NULL;
    double *s0, *s1, *s_before, *s_after, f[6], t[36], d[2], nan, inf;
    double values[LRB_PARAM_VALUES_LEN];
    lrb_step_report rep;
    lrb_geometry2d g;
    lrb_status rc;
    char small[8], short_len[64];
    size_t full, written = 0, n, LEN;
    l.buf = buf;
    l.len = len;
    nan = strtod("nan", NULL);
    inf = strtod("inf", NULL);
    if (p == NULL) {
        return 1;
    }
    LEN = len_of(lrb_state_len, p);
    s0 = doubles(LEN);
    s1 = doubles(LEN + 1);
    s_before = doubles(LEN);
    s_after = doubles(LEN);
    snprintf(short_len, sizeof short_len, "`state_len` = %u, expected %u", (unsigned)(LEN - 1),
             (unsigned)LEN);

    /* Parameters. */
    warning_checks(&l, p);
    expect(&l, lrb_params_preset(NULL, &q), LRB_ERR_NULL_ARGUMENT, "`name`", "preset NULL name");
    expect(&l, lrb_params_preset("thesis-lrb", NULL), LRB_ERR_NULL_ARGUMENT, "`out`",
           "preset NULL out");
    expect(&l, lrb_params_preset("nope", &q), LRB_ERR_UNKNOWN_NAME, "nope", "unknown preset");
    expect(&l, lrb_params_from_toml("geometry = [", 12, &q), LRB_ERR_PARSE, "TOML",
           "TOML syntax error");
    expect(&l, lrb_params_from_toml(NULL, 3, &q), LRB_ERR_NULL_ARGUMENT, "`text`",
           "TOML NULL text");
    expect(&l, lrb_params_from_toml("\xff\xfe", 2, &q), LRB_ERR_PARSE, "UTF-8",
           "TOML not UTF-8");
    expect(&l, lrb_params_from_toml(BAD_TOML_ALPHA, strlen(BAD_TOML_ALPHA), &q),
           LRB_ERR_INVALID_PARAMS, "lead.alpha", "TOML alpha out of range");
    expect(&l, lrb_params_from_json("{}", 2, &q), LRB_ERR_PARSE, "geometry",
           "JSON missing field");
    {
        const char *bad = "{\"geometry\": 1, \"bogus\": 2}";
        expect(&l, lrb_params_from_json(bad, strlen(bad), &q), LRB_ERR_PARSE, "JSON",
               "JSON invalid field");
    }
    lrb_params_to_values(p, values, LRB_PARAM_VALUES_LEN);
    expect(&l, lrb_params_from_values(values, 5, &q), LRB_ERR_BAD_LENGTH, "`values`",
           "values wrong length");
    expect(&l, lrb_params_from_values(NULL, LRB_PARAM_VALUES_LEN, &q), LRB_ERR_NULL_ARGUMENT,
           "`values`", "values NULL");
    values[13] = nan;
    expect(&l, lrb_params_from_values(values, LRB_PARAM_VALUES_LEN, &q), LRB_ERR_NON_FINITE,
           "values[13] (lead.alpha)", "values NaN");
    values[13] = 1.5;
    expect(&l, lrb_params_from_values(values, LRB_PARAM_VALUES_LEN, &q), LRB_ERR_INVALID_PARAMS,
           "values[13] (lead.alpha)", "values alpha out of range");
    check(&l, q == NULL, "no parameter handle was handed out by the failed calls");
    expect(&l, lrb_params_to_values(p, values, 3), LRB_ERR_BAD_LENGTH, "`values`",
           "to_values short buffer");

    /* Kernel. */
    lrb_state_init(p, s0, LEN);
    memcpy(s_before, s0, LEN * sizeof(double));
    d[0] = 10.0;
    d[1] = 0.9;
#define KERNEL(P, S0, S1, SL, D, DT, KIND, F, T, R) \
    (fill(f, 6), fill(t, 36), fill(s1, LEN + 1), lrb_integrate(P, S0, S1, SL, D, DT, KIND, F, T, R))
    rep.dt_scale = 1.0;
    expect(&l, KERNEL(NULL, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NULL_ARGUMENT, "`params`", "kernel NULL params");
    expect(&l, KERNEL(p, NULL, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NULL_ARGUMENT, "`state0`", "kernel NULL state0");
    expect(&l, KERNEL(p, s0, NULL, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NULL_ARGUMENT, "`state1`", "kernel NULL state1");
    expect(&l, KERNEL(p, s0, s1, LEN - 1, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_BAD_LENGTH, short_len, "kernel state_len too short");
    expect(&l, KERNEL(p, s0, s1, LEN + 1, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_BAD_LENGTH, "`state_len`", "kernel state_len too long");
    expect(&l, KERNEL(p, s1, s1 + 1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_OVERLAP, "overlap", "kernel overlapping state0/state1");
    expect(&l, KERNEL(p, s0, s0, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_OVERLAP, "in_place", "kernel state1 == state0");
    expect(&l, KERNEL(p, s0, s1, LEN, NULL, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NULL_ARGUMENT, "`deformation`", "kernel NULL deformation");
    d[0] = nan;
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NON_FINITE, "deformation[0] (u)", "kernel NaN u");
    d[0] = 10.0;
    d[1] = -inf;
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NON_FINITE, "deformation[1] (w)", "kernel -inf w");
    d[1] = 0.9;
    expect(&l, KERNEL(p, s0, s1, LEN, d, nan, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NON_FINITE, "`dt`", "kernel NaN dt");
    expect(&l, KERNEL(p, s0, s1, LEN, d, -1.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_INVALID_ARGUMENT, "`dt`", "kernel negative dt");
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, 2, f, t, &rep), LRB_ERR_UNKNOWN_ENUM,
           "`tangent_kind` = 2", "kernel tangent kind 2 (secant, not provided)");
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, -7, f, t, &rep), LRB_ERR_UNKNOWN_ENUM,
           "`tangent_kind` = -7", "kernel tangent kind -7");
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, NULL, t, &rep),
           LRB_ERR_NULL_ARGUMENT, "`force`", "kernel NULL force");
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, NULL, &rep),
           LRB_ERR_NULL_ARGUMENT, "`tangent`", "kernel NULL tangent with a tangent requested");
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, NULL),
           LRB_ERR_NULL_ARGUMENT, "`report`", "kernel NULL report");
    check(&l, untouched(f, 6) && untouched(t, 36) && untouched(s1, LEN),
          "no output written by the rejected calls");
    rep.dt_scale = 0.0;
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_INVALID_ARGUMENT, "dt_scale", "kernel dt_scale 0");
    rep.dt_scale = nan;
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NON_FINITE, "dt_scale", "kernel dt_scale NaN");
    rep.dt_scale = 1.0;
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_NONE, f, NULL, &rep), LRB_OK, NULL,
           "kernel NULL tangent allowed with LRB_TANGENT_NONE");
    check(&l, untouched(t, 36) && !untouched(f, 3), "NONE: force written, tangent untouched");
    s0[8] = nan;
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_NON_FINITE, "state0[8] (z)", "kernel NaN in state0");
    s0[8] = 0.0;
    s0[4] = 2.0;
    expect(&l, KERNEL(p, s0, s1, LEN, d, 0.0, LRB_TANGENT_CONSISTENT, f, t, &rep),
           LRB_ERR_INVALID_STATE, "theta", "kernel tilt out of range in state0");
    check(&l, rep.dt_scale == 1.0, "no report written for a refused state0");
    s0[4] = 0.0;
    check(&l, same(s0, s_before, LEN), "state0 never modified");

    /* A failed step: 100 m sideways and 1 m of uplift, outside the model's range
       (docs/reliability.md section 2). */
    d[0] = 1.0e5;
    d[1] = -1000.0;
    rep.dt_scale = 1.5;
    rc = KERNEL(p, s0, s1, LEN, d, 0.01, LRB_TANGENT_CONSISTENT, f, t, &rep);
    check(&l, rc == LRB_ERR_OUT_OF_RANGE && !lrb_status_is_recoverable(rc),
          "kernel: out of range, not recoverable");
    say(&l, "     -> %s, dt_scale %g, %u iterations\n", lrb_status_name(rc), rep.dt_scale,
        rep.local_iterations);
    check(&l, rep.dt_scale == 0.5, "kernel: dt_scale 0.5 after a fatal step failure");
    check(&l, untouched(f, 6) && untouched(t, 36) && untouched(s1, LEN),
          "kernel: nothing but the report written after a step failure");
    check(&l, same(s0, s_before, LEN), "kernel: state0 unchanged after a step failure");

    /* In place: unchanged on failure. */
    rep.dt_scale = 1.0;
    rc = lrb_integrate_in_place(p, s0, LEN, d, 0.01, LRB_TANGENT_CONSISTENT, f, t, &rep);
    check(&l, rc == LRB_ERR_OUT_OF_RANGE && same(s0, s_before, LEN),
          "in place: state unchanged after a step failure");
    expect(&l, lrb_integrate_in_place(p, s0, LEN - 2, d, 0.0, 4, f, t, &rep), LRB_ERR_BAD_LENGTH,
           "`state_len`", "in place wrong length");

    /* 2-D kernel: two-node records. */
    g = vertical(117.0);
    {
        double ug[6] = {0.0, 0.0, 0.0, 5.0, -0.9, 0.0};
        size_t n2 = len_of(lrb_element2d_state_len, p);
        double *r0 = doubles(n2), *r1 = doubles(n2);
        char want[96];
        lrb_element2d_state_init(p, r0, n2);
        rep.dt_scale = 1.0;
        snprintf(want, sizeof want, "expected %u", (unsigned)n2);
        expect(&l, lrb_integrate_2d(p, &g, s0, s1, LEN, ug, 0.0, 4, f, t, &rep),
               LRB_ERR_BAD_LENGTH, want, "2-D kernel with a bearing record (too short)");
        full = lrb_last_error_message(NULL, 0);
        {
            char *msg = (char *)calloc(full + 1, 1);
            lrb_last_error_message(msg, full + 1);
            check(&l, strstr(msg, "lrb_element2d_state_len") != NULL,
                  "the 2-D kernel's length message names lrb_element2d_state_len");
            free(msg);
        }
        expect(&l, lrb_integrate_2d(p, NULL, r0, r1, n2, ug, 0.0, 4, f, t, &rep),
               LRB_ERR_NULL_ARGUMENT, "`geometry`", "2-D kernel NULL geometry");
        ug[4] = nan;
        expect(&l, lrb_integrate_2d(p, &g, r0, r1, n2, ug, 0.0, 4, f, t, &rep),
               LRB_ERR_NON_FINITE, "displacement[4] (uy_J)", "2-D kernel NaN displacement");
        ug[4] = -0.9;
        g.shear_distance = 1.5;
        expect(&l, lrb_integrate_2d(p, &g, r0, r1, n2, ug, 0.0, 4, f, t, &rep),
               LRB_ERR_INVALID_ARGUMENT, "geometry.shear_distance", "2-D kernel bad geometry");
        g = vertical(117.0);
        expect(&l, lrb_integrate_2d(p, &g, r0, r1, n2, ug, 0.0, 3, f, t, &rep),
               LRB_ERR_UNKNOWN_ENUM, "tangent_kind", "2-D kernel tangent kind 3");
        expect(&l, lrb_integrate_2d(p, &g, r0, r1, n2, ug, 0.0, LRB_TANGENT_ELASTIC, f, t, &rep),
               LRB_OK, NULL, "2-D kernel elastic tangent");
        {
            double k0[36];
            lrb_initial_tangent_2d(p, &g, k0);
            check(&l, same(k0, t, 36), "2-D elastic tangent is the initial stiffness");
        }
        check(&l, same(r1 + (n2 - 6), ug, 6),
              "2-D kernel: the trial record ends with the displacements it was solved for");
        r0[8] = nan;
        expect(&l, lrb_integrate_2d(p, &g, r0, r1, n2, ug, 0.0, 4, f, t, &rep),
               LRB_ERR_NON_FINITE, "state0[8] (z)", "2-D kernel NaN in state0");
        free(r0);
        free(r1);
    }

    /* Handle. */
    expect(&l, lrb_element_new(NULL, &e), LRB_ERR_NULL_ARGUMENT, "`params`", "new NULL params");
    expect(&l, lrb_element_new(p, &e), LRB_OK, NULL, "new");
    d[0] = 20.0;
    d[1] = 0.9;
    expect(&l, lrb_element_set_trial(NULL, d, 2, 0.0, NULL), LRB_ERR_NULL_ARGUMENT, "`e`",
           "set_trial NULL element");
    expect(&l, lrb_element_set_trial(e, d, 2, 0.0, NULL), LRB_OK, NULL, "set_trial");
    expect(&l, lrb_element_commit(e), LRB_OK, NULL, "commit");
    lrb_element_committed_state(e, s_before, LEN);
    {
        double f_before[3], t_before[6];
        lrb_element_resisting_force(e, f_before, 3);
        lrb_element_tangent(e, t_before, 6);
        expect(&l, lrb_element_set_trial(e, d, 3, 0.0, NULL), LRB_ERR_BAD_LENGTH, "`input`",
               "set_trial wrong length for a basic element");
        expect(&l, lrb_element_set_trial(e, NULL, 2, 0.0, NULL), LRB_ERR_NULL_ARGUMENT,
               "`input`", "set_trial NULL input");
        d[1] = nan;
        expect(&l, lrb_element_set_trial(e, d, 2, 0.0, NULL), LRB_ERR_NON_FINITE,
               "input[1] (w)", "set_trial NaN");
        d[1] = 0.9;
        expect(&l, lrb_element_set_trial(e, d, 2, inf, NULL), LRB_ERR_NON_FINITE, "`dt`",
               "set_trial infinite dt");
        d[0] = 1.0e5;
        d[1] = -1000.0; /* 100 m sideways, 1 m up: outside the model's range */
        rep.dt_scale = 1.0;
        rc = lrb_element_set_trial(e, d, 2, 0.01, &rep);
        check(&l, rc == LRB_ERR_OUT_OF_RANGE && !lrb_status_is_recoverable(rc) && rep.dt_scale == 0.5,
              "set_trial: out of range, not recoverable, dt_scale 0.5");
        check(&l, lrb_element_status(e) == rc, "sticky status holds the failure");
        expect(&l, lrb_element_commit(e), LRB_ERR_TRIAL_FAILED, "set_trial failed",
               "commit refused after a failed trial");
        lrb_element_committed_state(e, s_after, LEN);
        check(&l, same(s_before, s_after, LEN), "committed state unchanged by the failed trial");
        lrb_element_resisting_force(e, f, 3);
        lrb_element_tangent(e, t, 6);
        check(&l, same(f, f_before, 3) && same(t, t_before, 6),
              "force and tangent still those of the last successful trial");
        expect(&l, lrb_element_revert_to_last_commit(e), LRB_OK, NULL, "revert");
        check(&l, lrb_element_status(e) == LRB_OK, "revert clears the sticky status");
        check(&l, lrb_element_status(NULL) == LRB_ERR_NULL_ARGUMENT, "status of NULL");
    }
    expect(&l, lrb_element_resisting_force(e, f, 6), LRB_ERR_BAD_LENGTH, "`force`",
           "resisting_force wrong length");
    expect(&l, lrb_element_tangent(e, t, 36), LRB_ERR_BAD_LENGTH, "`tangent`",
           "tangent wrong length");
    expect(&l, lrb_element_tangent(e, NULL, 6), LRB_ERR_NULL_ARGUMENT, "`tangent`",
           "tangent NULL");
    expect(&l, lrb_element_committed_state(e, s1, LEN + 1), LRB_ERR_BAD_LENGTH, "`state`",
           "committed_state wrong length");
    memcpy(s1, s_before, LEN * sizeof(double));
    s1[2] = inf;
    expect(&l, lrb_element_set_committed_state(e, s1, LEN), LRB_ERR_NON_FINITE, "state[2] (F)",
           "import non-finite state");
    lrb_element_committed_state(e, s_after, LEN);
    check(&l, same(s_before, s_after, LEN), "element unchanged by the rejected import");

    /* Responses. */
    check(&l, lrb_response_id("noSuchThing") == -1, "unknown response name gives -1");
    last_message(small, sizeof small);
    full = lrb_last_error_message(NULL, 0);
    check(&l, full > sizeof small && strlen(small) == sizeof small - 1,
          "last error message truncated to the buffer, NUL-terminated, full length returned");
    check(&l, lrb_response_id(NULL) == -1, "NULL response name gives -1");
    expect(&l, lrb_element_response(e, 999, f, 6, &written), LRB_ERR_UNKNOWN_ENUM, "`id` = 999",
           "unknown response id");
    expect(&l, lrb_element_response(e, lrb_response_id("localForce"), f, 6, &written),
           LRB_ERR_INVALID_ARGUMENT, "2-D", "localForce of a basic element");
    expect(&l, lrb_element_response(e, lrb_response_id("tangent"), f, 2, &written),
           LRB_ERR_BAD_LENGTH, "needs 6", "response buffer too small");
    expect(&l, lrb_element_response(e, lrb_response_id("z"), f, 6, NULL), LRB_ERR_NULL_ARGUMENT,
           "`written`", "response NULL written");
    expect(&l, lrb_element_response(e, lrb_response_id("basicForce"), f, 6, &written), LRB_OK,
           NULL, "basicForce");
    {
        double force3[3];
        lrb_element_resisting_force(e, force3, 3);
        check(&l, written == 3 && same(f, force3, 3), "basicForce of a basic element is (F, P, M)");
    }
    expect(&l, lrb_element_response_len(e, lrb_response_id("committedState"), &n), LRB_OK, NULL,
           "response_len");
    check(&l, n == LEN, "committedState has lrb_state_len entries");
    check(&l, lrb_element_state_len(e) == LEN, "a basic handle's record is the 2-D bearing record");
    expect(&l, lrb_element_response(e, lrb_response_id("z"), f, 1, &written), LRB_OK, NULL, "z");
    check(&l, written == 1 && f[0] == s_before[8], "z is the state's z");

    /* 2-D handle. */
    g.node_j[1] = 0.0; /* coincident nodes need an orientation */
    expect(&l, lrb_element_new_2d(p, &g, &e2), LRB_ERR_INVALID_ARGUMENT, "geometry.orientation",
           "2-D element with coincident nodes and no orientation");
    g.orientation[1] = 1.0;
    expect(&l, lrb_element_new_2d(p, &g, &e2), LRB_OK, NULL, "zero-length 2-D element");
    {
        double ug[6] = {0.0, 0.0, 0.0, 5.0, -0.9, 0.0}, loc[6];
        expect(&l, lrb_element_set_trial(e2, ug, 2, 0.0, NULL), LRB_ERR_BAD_LENGTH, "2-D",
               "set_trial: 2 inputs for a 2-D element");
        expect(&l, lrb_element_set_trial(e2, ug, 6, 0.0, NULL), LRB_OK, NULL, "2-D set_trial");
        expect(&l, lrb_element_resisting_force(e2, f, 3), LRB_ERR_BAD_LENGTH, "needs 6",
               "2-D resisting_force with 3");
        expect(&l, lrb_element_response(e2, lrb_response_id("localForce"), loc, 6, &written),
               LRB_OK, NULL, "2-D localForce");
        expect(&l, lrb_element_response(e2, lrb_response_id("basicDeformation"), loc, 6, &written),
               LRB_OK, NULL, "2-D basicDeformation");
        check(&l, written == 3 && loc[0] == -0.9 && loc[1] == -5.0,
              "2-D basic deformations (axial, shear, rotation) of node J moved by (5, -0.9)");
    }
    lrb_element_free(e2);
    lrb_element_free(e);
    lrb_element_free(NULL);
    lrb_params_free(NULL);
    lrb_params_free(p);
    free(s0);
    free(s1);
    free(s_before);
    free(s_after);
    say(&l, "%d of %d checks failed\n", l.failures, l.checks);
    return l.failures;
}

/* ----------------------------------------------------------------- panic -- */

int ctest_panic(char *buf, size_t len) {
    log_t l = {0};
    lrb_params *p = thesis();
    lrb_element *e = NULL;
    double d[2] = {10.0, 0.9}, f[3];
    l.buf = buf;
    l.len = len;
    expect(&l, lrb_debug_panic(), LRB_ERR_PANIC, "deliberate panic",
           "lrb_debug_panic is caught and reported");
    expect(&l, lrb_element_new(p, &e), LRB_OK, NULL, "new");
    expect(&l, lrb_element_set_trial(e, d, 2, 0.0, NULL), LRB_OK, NULL, "set_trial");
    expect(&l, lrb_element_commit(e), LRB_OK, NULL, "commit");
    expect(&l, lrb_element_debug_panic(e), LRB_ERR_PANIC, "lrb_element_debug_panic",
           "panic inside an element call");
    check(&l, lrb_element_status(e) == LRB_ERR_POISONED, "the element is poisoned");
    expect(&l, lrb_element_set_trial(e, d, 2, 0.0, NULL), LRB_ERR_POISONED, "poisoned",
           "set_trial on a poisoned element");
    expect(&l, lrb_element_commit(e), LRB_ERR_POISONED, "poisoned", "commit on a poisoned element");
    expect(&l, lrb_element_revert_to_last_commit(e), LRB_OK, NULL, "revert clears the poison");
    check(&l, lrb_element_status(e) == LRB_OK, "status OK after the revert");
    expect(&l, lrb_element_set_trial(e, d, 2, 0.0, NULL), LRB_OK, NULL,
           "set_trial works again after the revert");
    expect(&l, lrb_element_resisting_force(e, f, 3), LRB_OK, NULL, "force after the revert");
    lrb_element_free(e);
    lrb_params_free(p);
    return l.failures;
}

/* ------------------------------------------------------ axial-load trial -- */

/* The axial-load-controlled trial of the basic and the 2-D element: P matches the target,
   the trial is that of lrb_element_set_trial at the solved entry bit for bit (forces,
   tangent), and every failure is typed, sticky and leaves the trial as it was. `w_out`
   receives the solved w at (u = 40 mm, P = 178 kN), compared with the Rust API. */
int ctest_axial_load(char *buf, size_t len, double *w_out) {
    log_t l = {0};
    lrb_params *p = thesis();
    lrb_element *e = NULL, *ref = NULL, *e2 = NULL;
    lrb_bearing_info info;
    lrb_geometry2d g;
    lrb_step_report rep;
    double in[2] = {40.0, 12345.0}, f[3], k[6], fr[3], kr[6], f_before[3], w = -1.0, pa;
    double ug[6] = {0.0, 0.0, 0.0, 40.0, 0.0, 0.0}, f2[6], scale;
    size_t written;
    l.buf = buf;
    l.len = len;
    expect(&l, lrb_params_info(p, &info), LRB_OK, NULL, "info");
    /* the tolerance of lrb_element_set_trial_axial_load: 1e-12 (|P| + max(G0 Ab, Qd)) */
    scale = info.shear_stiffness * info.rubber_thickness;
    if (info.characteristic_strength > scale) {
        scale = info.characteristic_strength;
    }
    expect(&l, lrb_element_new(p, &e), LRB_OK, NULL, "new");
    expect(&l, lrb_element_new(p, &ref), LRB_OK, NULL, "new (reference)");
    rep.dt_scale = 1.0;
    expect(&l, lrb_element_set_trial_axial_load(e, in, 2, 1, 178.0, 0.0, &rep, &w), LRB_OK, NULL,
           "axial-load trial at u = 40, P = 178 (input[1] not read)");
    *w_out = w;
    expect(&l, lrb_element_response(e, lrb_response_id("P"), &pa, 1, &written), LRB_OK, NULL,
           "response P");
    check(&l, fabs(pa - 178.0) <= 1e-12 * (178.0 + scale), "P matches 178 kN within 1e-12 scale");
    check(&l, rep.dt_scale == 1.0 && rep.local_iterations > 0, "report of the last trial");
    in[1] = w;
    expect(&l, lrb_element_set_trial(ref, in, 2, 0.0, NULL), LRB_OK, NULL, "set_trial at solved w");
    lrb_element_resisting_force(e, f, 3);
    lrb_element_tangent(e, k, 6);
    lrb_element_resisting_force(ref, fr, 3);
    lrb_element_tangent(ref, kr, 6);
    check(&l, same(f, fr, 3) && same(k, kr, 6),
          "forces and tangent are those of set_trial at the solved w, bit for bit");
    check(&l, k[4] > 0.0, "the returned tangent has dP/dw > 0");
    expect(&l, lrb_element_commit(e), LRB_OK, NULL, "commit the axial-load trial");

    /* failures: typed, sticky, the trial kept */
    memcpy(f_before, f, sizeof f);
    rep.dt_scale = 1.0;
    expect(&l, lrb_element_set_trial_axial_load(e, in, 2, 1, -1.0e4, 0.0, &rep, &w),
           LRB_ERR_INVALID_ARGUMENT, "cavitation plateau", "more tension than the plateau");
    check(&l, w == in[1], "solved not written on failure");
    check(&l, rep.dt_scale < 1.0, "dt_scale below 1 after the failure");
    check(&l, lrb_element_status(e) == LRB_ERR_INVALID_ARGUMENT, "the failure is sticky");
    expect(&l, lrb_element_commit(e), LRB_ERR_TRIAL_FAILED, NULL, "commit refused after it");
    lrb_element_resisting_force(e, f, 3);
    check(&l, same(f, f_before, 3), "the trial is left as before");
    expect(&l, lrb_element_set_trial_axial_load(e, in, 2, 1, NAN, 0.0, NULL, NULL),
           LRB_ERR_NON_FINITE, "axial_force", "NaN axial force");
    expect(&l, lrb_element_set_trial_axial_load(e, in, 2, 2, 178.0, 0.0, NULL, NULL),
           LRB_ERR_INVALID_ARGUMENT, "dof", "dof past the input");
    expect(&l, lrb_element_set_trial_axial_load(e, in, 3, 1, 178.0, 0.0, NULL, NULL),
           LRB_ERR_BAD_LENGTH, "input", "wrong input length");
    expect(&l, lrb_element_set_trial_axial_load(e, in, 2, 1, 178.0, -1.0, NULL, NULL),
           LRB_ERR_INVALID_ARGUMENT, "dt", "negative dt");
    expect(&l, lrb_element_set_trial_axial_load(e, in, 2, 1, 178.0, 0.0, NULL, NULL), LRB_OK,
           NULL, "a successful axial-load trial clears the status");
    check(&l, lrb_element_status(e) == LRB_OK, "status OK again");

    /* the two-node 2-D element: node J's uy (entry 4) */
    g = vertical(info.height);
    expect(&l, lrb_element_new_2d(p, &g, &e2), LRB_OK, NULL, "2-D element");
    expect(&l, lrb_element_set_trial_axial_load(e2, ug, 6, 4, 178.0, 0.0, NULL, &w), LRB_OK,
           NULL, "2-D axial-load trial on uy_J");
    expect(&l, lrb_element_response(e2, lrb_response_id("P"), &pa, 1, &written), LRB_OK, NULL,
           "2-D response P");
    check(&l, fabs(pa - 178.0) <= 1e-12 * (178.0 + scale) && w < 0.0,
          "2-D: P = 178 kN with node J moved down");
    lrb_element_resisting_force(e2, f2, 6);
    check(&l, fabs(f2[4] + 178.0) <= 1e-9 * 178.0, "2-D: the vertical force at node J is -P");

    lrb_element_free(e2);
    lrb_element_free(ref);
    lrb_element_free(e);
    lrb_params_free(p);
    say(&l, "%d of %d checks failed\n", l.failures, l.checks);
    return l.failures;
}
