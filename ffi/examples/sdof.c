/*
 * sdof.c -- a small C host of liblrb: a single-degree-of-freedom isolated mass on one
 * lead-rubber bearing under a recorded ground motion.
 *
 * Bearing: read from a TOML parameter file; the shipped ffi/examples/data/lrb-700.toml is
 * a full-scale bearing (Do = 700 mm, 150 mm lead core, 25 layers of 8 mm rubber,
 * G0 = 0.4 MPa, Qd = 178 kN) carrying W = 2000 kN, i.e. a mass m = W/g. The name
 * "thesis-lrb" selects the preset of Lalwani (2017) instead (a small laboratory bearing:
 * give it the thesis's 178 kN and a scaled-down record, or it reaches its critical point).
 *
 * Model: one dynamic DOF, the lateral displacement u of the mass relative to the ground,
 *     m u'' + c u' + F(u, w) = -m a_g(t),
 * with the axial load held at the weight by the vertical shortening w (a quasi-static
 * constraint P(u, w) = W, solved together with u). Viscous damping c = 2 zeta m omega,
 * zeta = 2 % at the rubber's shear stiffness; the lead core adds the hysteretic damping.
 *
 * Integration: Newmark average acceleration (gamma = 1/2, beta = 1/4) with Newton
 * iterations on (u, w) using the element's consistent tangent (quadratic convergence).
 * The bearing state is host-owned (the stateless kernel lrb_integrate, UMAT style):
 * each iteration solves the trial from the committed record state0 into state1; the
 * converged state1 is committed by copying it over state0. The records are sized at
 * run time with lrb_state_len (their length depends on the parameters: the springs'
 * tension memory). A failed state determination that lrb_status_is_recoverable()
 * accepts (or a Newton failure) cuts the step in halves.
 *
 * Build (after `cargo build --release -p lead-rubber-ffi`, from the repository root):
 *     cc -std=c99 -O2 -Iinclude ffi/examples/sdof.c target/release/liblrb.a \
 *        -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc -o sdof
 * or against an installed library (ffi/install.sh PREFIX):
 *     cc -std=c99 -O2 ffi/examples/sdof.c $(pkg-config --cflags --libs lrb) -lm -o sdof
 * Run:
 *     ./sdof ffi/examples/data/FF02a_NORTHR_LOS000.csv ffi/examples/data/lrb-700.toml \
 *            [weight_kN = 2000] [scale = 1] [max_steps]
 * Prints one line per time step (time, ground acceleration, u, F, P, Newton iterations),
 * the peak displacement and the limit states the bearing went past (LRB_LIMIT_*).
 */
#include "lrb.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define G_MM_S2 9806.65 /* standard gravity in mm/s^2 */
#define ZETA 0.02
#define BETA 0.25
#define GAMMA 0.5
#define MAX_ITERATIONS 25
#define MAX_CUTS 6

/* Names of the LRB_LIMIT_* bits, bit k = 1 << k. */
static const char *const LIMIT_NAMES[] = {"tension",       "cavitation",
                                          "past_critical", "shear_rupture",
                                          "displacement_capacity", "tensile_rupture"};

typedef struct {
    const lrb_params *params;
    size_t len; /* doubles in one state record (lrb_state_len) */
    double *s1; /* the trial record of the current state determination */
    double m, c, weight, tol;
} model;

/* Committed state of the host: displacement, velocity, acceleration, shortening, the
   bearing's forces (F, P, M) and its state record (md->len doubles). */
typedef struct {
    double u, v, a, w;
    double f[3];
    double *s;
} dof_state;

typedef struct {
    long iterations;
    int max_iterations;
    int cuts;
    unsigned limits; /* LRB_LIMIT_* bits of every committed step */
} stats;

/* A host state with its own record of `len` doubles (0 on success). */
static int dof_new(dof_state *x, size_t len) {
    x->u = x->v = x->a = x->w = 0.0;
    x->f[0] = x->f[1] = x->f[2] = 0.0;
    x->s = calloc(len, sizeof(double));
    return x->s == NULL ? -1 : 0;
}

/* Copies a host state, record included. */
static void dof_copy(dof_state *to, const dof_state *from, size_t len) {
    double *s = to->s;
    *to = *from;
    to->s = s;
    memcpy(to->s, from->s, len * sizeof(double));
}

static void fail(const char *what, lrb_status rc) {
    char msg[512];
    lrb_last_error_message(msg, sizeof msg);
    fprintf(stderr, "sdof: %s failed: %s: %s\n", what, lrb_status_name(rc), msg);
}

/* Static preload: Newton on w at u = 0 until P = W. */
static int preload(const model *md, dof_state *x) {
    int it;
    x->u = x->v = x->a = x->w = 0.0;
    if (lrb_state_init(md->params, x->s, md->len) != LRB_OK) {
        return -1;
    }
    for (it = 1; it <= MAX_ITERATIONS; it++) {
        double d[2], f[3], k[6];
        lrb_step_report rep;
        lrb_status rc;
        d[0] = 0.0;
        d[1] = x->w;
        rep.dt_scale = 1.0;
        rc = lrb_integrate(md->params, x->s, md->s1, md->len, d, 0.0, LRB_TANGENT_CONSISTENT, f,
                           k, &rep);
        if (rc != LRB_OK) {
            fail("preload", rc);
            return -1;
        }
        if (fabs(f[1] - md->weight) <= md->tol) {
            memcpy(x->s, md->s1, md->len * sizeof(double)); /* commit */
            memcpy(x->f, f, sizeof f);
            printf("# preload: w = %.6f mm gives P = %.6f kN after %d iterations\n", x->w, f[1],
                   it);
            return 0;
        }
        x->w += (md->weight - f[1]) / k[4]; /* k[4] = dP/dw */
    }
    return -1;
}

/* One Newmark step of length dt from the committed state x to y, ground acceleration ag1
   (mm/s^2) at the end. Returns LRB_OK, a status of lrb_integrate, or -1 when Newton does
   not converge. */
static lrb_status newmark_step(const model *md, const dof_state *x, double dt, double ag1,
                               dof_state *y, int *iterations, stats *st) {
    const double a0 = 1.0 / (BETA * dt * dt), a1 = GAMMA / (BETA * dt);
    double u = x->u, w = x->w;
    int it;
    for (it = 1; it <= MAX_ITERATIONS; it++) {
        double d[2], f[3], k[6], acc, vel, ru, rw, j11, j12, j21, j22, det;
        lrb_step_report rep;
        lrb_status rc;
        d[0] = u;
        d[1] = w;
        rep.dt_scale = 1.0;
        rc = lrb_integrate(md->params, x->s, md->s1, md->len, d, dt, LRB_TANGENT_CONSISTENT, f, k,
                           &rep);
        *iterations = it;
        if (rc != LRB_OK) {
            return rc; /* rep.dt_scale < 1 tells how much to cut */
        }
        acc = a0 * (u - x->u) - x->v / (BETA * dt) - (0.5 / BETA - 1.0) * x->a;
        vel = x->v + dt * ((1.0 - GAMMA) * x->a + GAMMA * acc);
        ru = md->m * acc + md->c * vel + f[0] + md->m * ag1;
        rw = f[1] - md->weight;
        if (fabs(ru) <= md->tol && fabs(rw) <= md->tol) {
            y->u = u;
            y->v = vel;
            y->a = acc;
            y->w = w;
            memcpy(y->f, f, sizeof f);
            memcpy(y->s, md->s1, md->len * sizeof(double));
            st->limits |= rep.limits;
            return LRB_OK;
        }
        /* Consistent tangent, column-major 3x2: k = {dF/du, dP/du, dM/du, dF/dw, dP/dw, dM/dw}. */
        j11 = md->m * a0 + md->c * a1 + k[0];
        j12 = k[3];
        j21 = k[1];
        j22 = k[4];
        det = j11 * j22 - j12 * j21;
        u += (-ru * j22 + j12 * rw) / det;
        w += (-rw * j11 + j21 * ru) / det;
    }
    return -1;
}

/* A step with cuts: on a recoverable failure, two half steps (ground acceleration
   interpolated linearly), recursively. */
static lrb_status advance(const model *md, const dof_state *x, double dt, double ag0, double ag1,
                          dof_state *y, int *iterations, stats *st, int depth) {
    lrb_status rc = newmark_step(md, x, dt, ag1, y, iterations, st);
    dof_state half;
    int i1 = 0, i2 = 0;
    double mid;
    if (rc == LRB_OK) {
        return rc;
    }
    if (depth >= MAX_CUTS || (rc != -1 && !lrb_status_is_recoverable(rc))) {
        return rc;
    }
    if (dof_new(&half, md->len) != 0) {
        return rc;
    }
    st->cuts++;
    mid = 0.5 * (ag0 + ag1);
    rc = advance(md, x, 0.5 * dt, ag0, mid, &half, &i1, st, depth + 1);
    if (rc == LRB_OK) {
        rc = advance(md, &half, 0.5 * dt, mid, ag1, y, &i2, st, depth + 1);
    }
    free(half.s);
    *iterations += i1 + i2;
    return rc;
}

/* Reads a whole text file (NULL on failure). */
static char *read_text(const char *path, size_t *len) {
    FILE *fp = fopen(path, "rb");
    char *text = NULL;
    long size;
    if (fp == NULL) {
        return NULL;
    }
    if (fseek(fp, 0, SEEK_END) == 0 && (size = ftell(fp)) >= 0 && fseek(fp, 0, SEEK_SET) == 0 &&
        (text = malloc((size_t)size + 1)) != NULL) {
        *len = fread(text, 1, (size_t)size, fp);
        text[*len] = 0;
    }
    fclose(fp);
    return text;
}

/* Parameters from a TOML file, or the preset "thesis-lrb". */
static lrb_status load_bearing(const char *arg, lrb_params **p) {
    char *text;
    size_t len = 0;
    lrb_status rc;
    if (strcmp(arg, "thesis-lrb") == 0) {
        return lrb_params_preset(arg, p);
    }
    text = read_text(arg, &len);
    if (text == NULL) {
        fprintf(stderr, "sdof: cannot read %s\n", arg);
        return LRB_ERR_PARSE;
    }
    rc = lrb_params_from_toml(text, len, p);
    free(text);
    return rc;
}

/* Reads time_s,accel_g samples (two '#' lines and a header line first). */
static double *read_record(const char *path, size_t *n, double *dt) {
    FILE *fp = fopen(path, "r");
    char line[256];
    double *ag = NULL, t, g, t_prev = 0.0;
    size_t cap = 0;
    *n = 0;
    *dt = 0.0;
    if (fp == NULL) {
        return NULL;
    }
    while (fgets(line, sizeof line, fp) != NULL) {
        if (line[0] == '#' || sscanf(line, "%lf,%lf", &t, &g) != 2) {
            continue;
        }
        if (*n == cap) {
            double *bigger;
            cap = cap ? 2 * cap : 1024;
            bigger = realloc(ag, cap * sizeof *ag);
            if (bigger == NULL) {
                free(ag);
                fclose(fp);
                return NULL;
            }
            ag = bigger;
        }
        if (*n == 1) {
            *dt = t - t_prev;
        }
        t_prev = t;
        ag[(*n)++] = g * G_MM_S2;
    }
    fclose(fp);
    return ag;
}

int main(int argc, char **argv) {
    lrb_params *p = NULL;
    lrb_bearing_info info;
    model md;
    dof_state x, y;
    stats st = {0, 0, 0, 0};
    double *ag, dt, weight = 2000.0, scale = 1.0, omega, peak = 0.0, t_peak = 0.0, f_peak = 0.0;
    double p_dev = 0.0;
    size_t n, i, k, max_steps = (size_t)-1, off_f = 0;
    lrb_status rc;

    if (argc < 3) {
        fprintf(stderr,
                "usage: %s RECORD.csv BEARING.toml|thesis-lrb [weight_kN] [scale] [max_steps]\n",
                argv[0]);
        return 2;
    }
    if (argc > 3) {
        weight = atof(argv[3]);
    }
    if (argc > 4) {
        scale = atof(argv[4]);
    }
    if (argc > 5) {
        max_steps = (size_t)atol(argv[5]);
    }
    if (lrb_abi_version() != LRB_ABI_VERSION) {
        fprintf(stderr, "sdof: liblrb ABI %u, compiled against %u\n", lrb_abi_version(),
                (unsigned)LRB_ABI_VERSION);
        return 1;
    }
    ag = read_record(argv[1], &n, &dt);
    if (ag == NULL || n < 2 || !(dt > 0.0)) {
        fprintf(stderr, "sdof: cannot read the record %s\n", argv[1]);
        return 1;
    }
    if ((rc = load_bearing(argv[2], &p)) != LRB_OK || (rc = lrb_params_info(p, &info)) != LRB_OK) {
        fail("parameters", rc);
        return 1;
    }
    md.params = p;
    /* The record length depends on the parameters (one tension memory per spring). */
    if ((rc = lrb_state_len(p, &md.len)) != LRB_OK ||
        (rc = lrb_state_offset(p, "F", &off_f)) != LRB_OK) {
        fail("state layout", rc);
        return 1;
    }
    md.s1 = calloc(md.len, sizeof(double));
    if (md.s1 == NULL || dof_new(&x, md.len) != 0 || dof_new(&y, md.len) != 0) {
        fprintf(stderr, "sdof: out of memory\n");
        return 1;
    }
    md.weight = weight;
    md.m = weight / G_MM_S2; /* kN s^2 / mm */
    omega = sqrt(info.shear_stiffness / md.m);
    md.c = 2.0 * ZETA * md.m * omega;
    md.tol = 1e-8 * weight;
    printf("# sdof: liblrb %s, bearing %s (H = %.0f mm, Tr = %.0f mm), W = %.1f kN, "
           "m = %.6g kN s^2/mm\n",
           lrb_version(), argv[2], info.height, info.rubber_thickness, weight, md.m);
    printf("# record %s: %u samples, dt = %.4f s, scale %.3f\n", argv[1], (unsigned)n, dt, scale);
    printf("# rubber period 2 pi sqrt(m / (G0 Ab/Tr)) = %.3f s, damping %.0f %%, Qd = %.2f kN\n",
           2.0 * 3.14159265358979323846 / omega, 100.0 * ZETA, info.characteristic_strength);
    printf("# state record: %u doubles (LRB_STATE_FIXED_LEN = %u, then eps_max[k])\n",
           (unsigned)md.len, (unsigned)LRB_STATE_FIXED_LEN);
    if (preload(&md, &x) != 0) {
        return 1;
    }
    printf("# step t_s ag_g u_mm F_kN P_kN iterations\n");
    for (i = 1; i < n && i <= max_steps; i++) {
        int iterations = 0;
        double f[3], s_u = 0.0;
        rc = advance(&md, &x, dt, scale * ag[i - 1], scale * ag[i], &y, &iterations, &st, 0);
        if (rc != LRB_OK) {
            if (rc == -1) {
                fprintf(stderr, "sdof: Newton did not converge at step %u\n", (unsigned)i);
            } else {
                fail("state determination", rc);
            }
            return 1;
        }
        dof_copy(&x, &y, md.len);
        /* The shear force of the committed record, read by name from the state layout;
           the axial force is an output of the state determination, not a record entry. */
        f[0] = x.s[off_f];
        f[1] = x.f[1];
        s_u = x.u;
        st.iterations += iterations;
        if (iterations > st.max_iterations) {
            st.max_iterations = iterations;
        }
        if (fabs(s_u) > peak) {
            peak = fabs(s_u);
            t_peak = (double)i * dt;
        }
        if (fabs(f[0]) > f_peak) {
            f_peak = fabs(f[0]);
        }
        if (fabs(f[1] - weight) > p_dev) {
            p_dev = fabs(f[1] - weight);
        }
        printf("%u %.4f %.5f %.6f %.6f %.6f %d\n", (unsigned)i, (double)i * dt,
               scale * ag[i] / G_MM_S2, x.u, f[0], f[1], iterations);
    }
    printf("peak displacement: %.17g mm at t = %.4f s\n", peak, t_peak);
    printf("peak shear force: %.6f kN; largest |P - W| = %.3g kN\n", f_peak, p_dev);
    printf("Newton iterations: %ld in total, at most %d per step, %d step cuts\n", st.iterations,
           st.max_iterations, st.cuts);
    printf("limit states reached:%s", st.limits == 0 ? " none" : "");
    for (k = 0; k < sizeof LIMIT_NAMES / sizeof LIMIT_NAMES[0]; k++) {
        if (st.limits & (1u << k)) {
            printf(" %s", LIMIT_NAMES[k]);
        }
    }
    printf("\n");
    free(ag);
    free(md.s1);
    free(x.s);
    free(y.s);
    lrb_params_free(p);
    return 0;
}
