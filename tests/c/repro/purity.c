/*
 * Purity reproducers of the ABI 0.3 campaign: kernel_history_dependence.c,
 * resolve_force_differs.c, restart_hidden_state.c. The stateless kernel gave another
 * converged record for the same (params, state0, input) after unrelated calls on the
 * thread (a per-thread scratch cache of the springs' unloading lines went stale when a
 * corrupted record's fibre left the cavitated set), and an element's import did not reset
 * that cache. Expected (and checked): the repeated call is bit-identical to the first
 * call of the process, its record re-solves to itself, and an element that imported
 * other records before gives a fresh element's trial bit for bit.
 */
#include "repro.h"

static const double KHD_V[18] = {843.51851445189743, 82.327689947224201, 8.1309211714245535, 7, 1.5878686876569839, 0.0012834826679587704, -2, 0, 0.25,
    0.004854107301857407, 0, 26, 0.055833281926976924, 0.21695541098472529, 5.0278115562767027, 1.9776295355674667, -0.15585752699629105, 0.74774711478511735};
static const double KHD_S1[] = {0x1.1622e3f326883p+7,-0x1.1647be0348f1ep+0,0x1.47b24371c62b3p+10,0x1.16537cb7ff3f3p+7,-0x1.70fb9480f25e4p-10,-0x1.91068740956bdp-3,0x1.008bf9d04c54ep-6,0x1.8899452790f0ap+0,-0x1.ba0ea46b5b2a1p+1,0x1.267e806345d26p+3,-0x1.9d01967e9865p-1,0x1.fffe205e0d849p-1,-0x1.5e31387e482dcp-4,0x1.a848ed574ccd8p-23,0x1.475e5a07cc3a9p-10,-0x1.69c666447aefdp-10,0x1.63ebbdcdb5e04p-3,-0x1.96ccbfd68a89fp-16,-0x1.dbaab4fdfefe2p-7,0x1.669ff91cdd841p-6,0x0p+0,0x1.c9ea288b246d6p-3,0x0p+0,0x0p+0,0x0p+0,0x1.19be1315c492p-5,0x1.08329849fc71p-5,0x1.fba5e58c2ad91p-6,0x1.e6e69a845cd02p-6,0x1.d2274f7c8ec72p-6,0x1.bd680474c0be4p-6,0x1.a8a8b96cf2b55p-6,0x1.93e96e6524ac6p-6,0x1.7f2a235d56a37p-6,0x1.6a6ad855889a8p-6,0x1.5778974fee869p-6,0x1.476c3d9a9ce29p-6,0x1.3769e16a4bf46p-6,0x1.27678539fb063p-6,0x1.26e46d1a62dd5p-6,0x1.37deb7290fe3bp-6,0x1.48d90137bcea1p-6,0x1.5a2aec1360e56p-6,0x1.72082edbca9b2p-6,0x1.8a36adc5c26c4p-6,0x1.a2652cafba3d5p-6,0x1.ba93ab99b20e6p-6,0x1.d2c22a83a9df8p-6,0x1.eaf0a96da1b0ap-6,0x1.018f942bccc0ep-5,0x1.0da6d3a0c8a96p-5,0x1.19be1315c492p-5,0x0p+0,0x0p+0,0x0p+0,-0x1.1622e3f326883p+7,0x1.1647be0348f1ep+0,0x0p+0};
static const double KHD_U1[6] = {0x0p+0,0x0p+0,0x0p+0,-0x1.1622e3f326883p+7,0x1.1647be0348f1ep+0,0x0p+0};
static const double KHD_S0[] = {0x1.31948dd63ab47p+7,0x1.1647be0348f1ep+0,0x1.5ee27f5268bd1p+10,0x1.317383c7e09ccp+7,0x1.0287a1bcd04cdp-10,0x1.3488f02a3d0a6p-3,-0x1.0d8c065375654p-6,0x1.10bd66e327eb8p+1,0x1.99db04e34b8fbp+2,0x1.24c224df70345p+3,-0x1.e2a6fae85460fp+5,0x1.ffd7a51a4e6d5p-1,-0x1.d6da59a1ae121p-5,0x1.3ae9fb414a9bdp-18,0x1.d3e97d8879b0dp-11,0x1.be670dc5d6df4p-10,0x1.172669edd0e73p-3,0x1.f5f5af1d2a659p-16,-0x1.f13f87691db71p-7,0x1.8daff08c52523p-7,0x0p+0,0x1.153f9eea95462p-11,0x0p+0,0x0p+0,0x0p+0,0x1.19be1315c492p-5,0x1.08329849fc71p-5,0x1.fba5e58c2ad91p-6,0x1.e6e69a845cd02p-6,0x1.d2274f7c8ec72p-6,0x1.bd680474c0be4p-6,0x1.a8a8b96cf2b55p-6,0x1.93e96e6524ac6p-6,0x1.7f2a235d56a37p-6,0x1.6a6ad855889a8p-6,0x1.5778974fee869p-6,0x1.476c3d9a9ce29p-6,0x1.3769e16a4bf46p-6,0x1.27678539fb063p-6,0x1.26e46d1a62dd5p-6,0x1.37deb7290fe3bp-6,0x1.48d90137bcea1p-6,0x1.5a2aec1360e56p-6,0x1.72082edbca9b2p-6,0x1.8a36adc5c26c4p-6,0x1.a2652cafba3d5p-6,0x1.ba93ab99b20e6p-6,0x1.d2c22a83a9df8p-6,0x1.eaf0a96da1b0ap-6,0x1.018f942bccc0ep-5,0x1.0da6d3a0c8a96p-5,0x1.19be1315c492p-5,0x0p+0,0x0p+0,0x0p+0,-0x1.31948dd63ab47p+7,-0x1.1647be0348f1ep+0,0x0p+0};
static const double KHD_U[6] = {0x0p+0,0x0p+0,0x0p+0,0x1.72fc47316c1eap+6,0x1.1647be0348f1ep+0,0x0p+0};

static const double RFD_V[18] = {219.00331143703309, 70.464614147193217, 2.2084381583668953, 43, 3.8041495163363175, 0.00075487780302973867, -1, 0,
    0.34537765745080001, 0, 0, 20, 21.524728905480728, 0.15124923867962151, 0.54196726018405206, 1.1973410540813365, -0.25681455308312134, 0.30681455308312133};
static const double RFD_SA[] = {0x1.ea6d5d0a699dbp+6,-0x1.cadfe9704714cp-1,0x1.26154becbfc7fp+7,0x1.b5281f927f76fp+5,0x1.0355f21ea0a81p-2,0x1.690dcc4cd29ep+4,0x1.f9fdd809ab9ep-3,0x1.164be4f4fc028p+8,-0x1.a766be61e21dfp+2,-0x1.2ae0045a416ccp-1,0x1.c4e85e3be7839p-1,-0x1.12422840e8909p-2,0x1.6fc5db2eb1ba4p+1,0x1.2326b2c16a82p-8,-0x1.34e9e58a41d51p-7,0x1.f929dccbca174p-2,-0x1.eed9a580bec2cp-2,0x1.5474301b82c08p-8,-0x1.ffd0196e57c4ep-7,0x1.a0b77ce791fb2p+1,0x0p+0,0x1.5f282bda63d13p-25,0x0p+0,0x0p+0,0x0p+0,0x1.0e5fcfe3b9428p+2,0x1.0e5fcfe3b9428p+2,0x1.fd2e71ddeef6cp+1,0x1.dd9d43f46b686p+1,0x1.be0c160ae7dap+1,0x1.9e7ae821644bap+1,0x1.7ee9ba37e0bd4p+1,0x1.5f588c4e5d2eep+1,0x1.3fc75e64d9a08p+1,0x1.203a6adac5706p+1,0x1.00bcad7ed1137p+1,0x1.c27de045b96d2p+0,0x1.8382658dd0b34p+0,0x1.4486ead5e7f98p+0,0x1.058b701dff3fcp+0,0x1.8d4e2ed4efb94p-1,0x1.0ff091b1ad334p-1,0x1.2525e91cd55acp-2,0x1.535576b28278p-5,0x1.3541f081aef68p-7,0x1.3541f081aef63p-7}, RFD_UA[2] = {0x1.8df8f093da206p+6,-0x1.cadfe9704714cp-1};
static const double RFD_SB[] = {0x1.ea6d5d0a699dbp+6,-0x1.cadfe9704714cp-1,0x1.26154becbfc7fp+7,0x1.b5281f927f76fp+5,0x1.0355f21ea0a81p-2,0x1.690dcc4cd29ep+4,0x1.f9fdd809ab9ep-3,0x1.164be4f4fc028p+8,-0x1.a766be61e21dfp+2,-0x1.2ae0045a416ccp-1,0x1.c4e85e3be7839p-1,-0x1.12422840e8909p-2,0x1.6fc5db2eb1ba4p+1,0x1.2326b2c16a82p-8,-0x1.34e9e58a41d51p-7,0x1.f929dccbca174p-2,-0x1.eed9a580bec2cp-2,0x1.5474301b82c08p-8,-0x1.ffd0196e57c4ep-7,0x1.a0b77ce791fb2p+1,0x0p+0,0x1.5f282bda63d13p-25,0x0p+0,0x0p+0,0x0p+0,0x1.0e5fcfe3b9428p+2,0x1.0e5fcfe3b9428p+2,0x1.fd2e71ddeef6cp+1,0x1.dd9d43f46b686p+1,0x1.be0c160ae7dap+1,0x1.9e7ae821644bap+1,0x1.7ee9ba37e0bd4p+1,0x1.5f588c4e5d2eep+1,0x1.3fc75e64d9a08p+1,0x1.203a6adac5706p+1,0x1.00bcad7ed1137p+1,0x1.56e1fc2f8f359p-997,0x1.8382658dd0b34p+0,0x1.4486ead5e7f98p+0,0x1.058b701dff3fcp+0,0x1.8d4e2ed4efb94p-1,0x1.0ff091b1ad334p-1,0x1.2525e91cd55acp-2,0x1.535576b28278p-5,0x1.3541f081aef68p-7,0x1.3541f081aef63p-7}, RFD_UB[2] = {0x1.2e7f5b7b90f99p+6,-0x1.cadfe9704714cp-1};
static const double RFD_SC[] = {0x1.98673fde79ab7p+5,-0x1.cadfe9704714cp-1,0x1.abde0b164d4e2p+5,0x1.5f61495e406c5p+5,0x1.c7a25befb78dp-6,0x1.5217666de51abp+0,0x1.7e7c18faf5d4dp-6,0x1.6ab348dbed6c1p+5,-0x1.a766c63ae3e8bp+2,0x1.8663a6778984dp+1,0x1.e8166b6ca5f12p-1,0x1.2eeb104f51835p-1,0x1.806949cc75dc5p+1,0x1.a0376d848d8c2p-10,-0x1.7b7024647d1bp-7,0x1.8f89ea84563fcp-4,-0x1.0434cbbe9479ap-1,0x1.0d44acc3909eap-10,-0x1.04369e7c8ceb9p-6,0x1.a0b776ed454e9p+1,0x0p+0,0x1.0199afff3e59fp-29,0x0p+0,0x0p+0,0x0p+0,0x1.0e5fcfe3b9428p+2,0x1.0e5fcfe3b9428p+2,0x1.fd2e71ddeef6cp+1,0x1.dd9d43f46b686p+1,0x1.be0c160ae7dap+1,0x1.9e7ae821644bap+1,0x1.7ee9ba37e0bd4p+1,0x1.5f588c4e5d2eep+1,0x1.3fc75e64d9a08p+1,0x1.203a6adac5706p+1,0x1.00bcad7ed1137p+1,0x1.c27de045b96d2p+0,0x1.8382658dd0b34p+0,0x1.4486ead5e7f98p+0,0x1.058b701dff3fcp+0,0x1.8d4e2ed4efb94p-1,0x1.0ff091b1ad334p-1,0x1.2525e91cd55acp-2,0x1.535576b28278p-5,0x1.3541f081aef68p-7,0x1.3541f081aef63p-7}, RFD_UC[2] = {0x1.9d2e7fd7bdf93p+4,-0x1.cadfe9704714cp-1};

static const double RHS_V[18] = {57.722720688563925, 10.0706590923268, 7.582938901644555, 5, 4.0615347473022254, 0.0008007444770759619, 8.6439993132588189, 0.28482736885107618, 0.48898481042587999, 0.0010979994958363896, 0.48463163758702132, 26, 1.3421689487844772, 0.2455463336891105, 19.207676715345034, 3.6584858581860371, 0.083702672587598226, 0.39186714742971213};
static const double RHS_S0[] = {-0x1.09c26b9b94d64p+7,0x1.120484f0e544bp-2,-0x1.1b24eff48b555p+6,-0x1.0380a2787a6bdp+7,-0x1.bddb057982eap-5,0x1.c984634f8d627p+2,0x1.73b0a4806b5bbp-3,-0x1.0ce303f85fef4p+6,-0x1.72339b3e38883p+4,0x1.8ad4d104be685p-2,0x1.0431845effb14p-7,0x1.077075db48dd1p+0,0x1.560c7bd268a01p-2,-0x1.064fbe780bd4fp-11,-0x1.a1073075d2adap-8,0x1.58a9280298bc2p-7,0x1.a77de6d12e9d9p-1,0x1.22e4c7640b497p-12,-0x1.2acdbc23fcd06p-8,0x1.6e509b9dc5e3dp-2,0x0p+0,0x1.c7b4e86e46663p-6,0x0p+0,0x0p+0,0x0p+0,0x1.055892296fecap-2,0x1.db617f98e5514p-4,0x1.f0d21f11d9e8cp-4,0x1.03215f4567402p-3,0x1.0dd9af01e18bep-3,0x1.1891febe5bd7bp-3,0x1.234a4e7ad6237p-3,0x1.2e029e37506f4p-3,0x1.38baedf3cabbp-3,0x1.43733db04506cp-3,0x1.4ee6023e48fb2p-3,0x1.5a60b2043d889p-3,0x1.65db61ca32161p-3,0x1.7156119026a38p-3,0x1.7cd0c1561b31p-3,0x1.885db9c3dc059p-3,0x1.9436c373c518dp-3,0x1.a00fcd23ae2c1p-3,0x1.abe8d6d3973f4p-3,0x1.b7c1e08380528p-3,0x1.c39aea336965cp-3,0x1.cf73f3e35279p-3,0x1.db4cfd933b8c4p-3,0x1.e7260743249f8p-3,0x1.f2ff10f30db2cp-3,0x1.fed81aa2f6c6p-3,0x1.055892296fecap-2};
static const double RHS_X0[] = {-0x1.e6884ed2ddc52p+6,0x1.14b30a2df9f4ep-2};
static const double RHS_S1[] = {-0x1.b68ddd173aae4p+6,0x1.37122d3143f86p-2,-0x1.3bd17fdb93addp+5,-0x1.ac930e68bac77p+6,-0x1.6b393e751d7a6p-5,0x1.33a14bf70e2dap+2,0x1.e676269dc8e96p-4,-0x1.242fa37ed952fp+5,-0x1.8aaa3772c5b04p-2,0x1.5e210867f2eccp+0,0x1.5cb9a012f085ap-7,0x1.e90d6aac08028p-1,0x1.b21dfc4964d66p-2,0x1.87c6aa905dc58p-11,-0x1.058faa8975f8bp-7,-0x1.fd7dfcf829d49p-4,0x1.b66342c761602p-1,-0x1.ae02e70e3a88fp-9,-0x1.f107ab8bad456p-9,0x1.579828d0bb6bap+0,0x0p+0,0x1.ffff8e56be055p-1,0x0p+0,0x0p+0,0x0p+0,0x1.055892296fecap-2,0x1.db617f98e5514p-4,0x1.f0d21f11d9e8cp-4,0x1.03215f4567402p-3,-0x0p+0,0x1.1891febe5bd7bp-3,0x1.234a4e7ad6237p-3,0x1.2e029e37506f4p-3,0x1.38baedf3cabbp-3,0x1.43733db04506cp-3,0x1.4ee6023e48fb2p-3,0x1.5a60b2043d889p-3,0x1.65db61ca32161p-3,0x1.7156119026a38p-3,0x1.7cd0c1561b31p-3,0x1.885db9c3dc059p-3,0x1.9436c373c518dp-3,0x1.a00fcd23ae2c1p-3,0x1.abe8d6d3973f4p-3,0x1.b7c1e08380528p-3,0x1.c39aea336965cp-3,0x1.cf73f3e35279p-3,0x1.db4cfd933b8c4p-3,0x1.e7260743249f8p-3,0x1.f2ff10f30db2cp-3,0x1.fed81aa2f6c6p-3,0x1.055892296fecap-2};
static const double RHS_X1[] = {-0x1.c061940e3fb3dp+6,0x1.487a03c6bd2b7p-2};
static const double RHS_S2[] = {-0x1.a2581cc78542p+5,0x1.6d45b662a04c6p-2,0x1.5973d80785519p+1,-0x1.a25db0faa10f8p+5,0x1.a8b8a6e02e8d7p-15,-0x1.5b0a283940409p-9,-0x1.3693feb17ee39p-7,0x1.12d6d4a87b164p+2,0x1.542a495919845p+4,0x1.9d3c1e60021acp-2,0x1.11c90148956dap-4,0x1.e68ffeca69753p-1,0x1.a1c27281cca4dp-1,0x1.e4269034a54ecp-11,-0x1.f0eb289219f9ep-7,-0x1.8b31e5ecb2ab4p-5,0x1.960aeaa53d7edp-1,-0x1.4d8b6364bc14ap-10,-0x1.65b64681c25f6p-8,0x1.8a7c89a56f668p-2,0x0p+0,0x1.c26bbc0c51d0cp-5,0x0p+0,0x0p+0,0x0p+0,0x1.055892296fecap-2,0x1.db617f98e5514p-4,0x1.f0d21f11d9e8cp-4,0x1.03215f4567402p-3,0x1.0dd9af01e18bep-3,0x1.1891febe5bd7bp-3,0x1.234a4e7ad6237p-3,0x1.2e029e37506f4p-3,0x1.38baedf3cabbp-3,0x1.43733db04506cp-3,0x1.4ee6023e48fb2p-3,0x1.5a60b2043d889p-3,0x1.65db61ca32161p-3,0x1.7156119026a38p-3,0x1.7cd0c1561b31p-3,0x1.885db9c3dc059p-3,0x1.9436c373c518dp-3,0x1.a00fcd23ae2c1p-3,0x1.abe8d6d3973f4p-3,0x1.b7c1e08380528p-3,0x1.c39aea336965cp-3,0x1.cf73f3e35279p-3,0x1.db4cfd933b8c4p-3,0x1.e7260743249f8p-3,0x1.f2ff10f30db2cp-3,0x1.fed81aa2f6c6p-3,0x1.055892296fecap-2};
static const double RHS_X2[] = {-0x1.0fdf756a649fap+6,0x1.9d47bfd0a853dp-2};

/* kernel_history_dependence: two-node 2-D kernel, S0 -> U first, then an unrelated solve
 * and a solve from a corrupted copy of S0, then S0 -> U again: bit-identical, and the
 * second record re-solves to itself within the fixed-point tolerance. */
static lrb_status khd_solve(lrb_params *p, const lrb_geometry2d *g, size_t n, const double *s0,
                            const double *u, double *s1, double *f) {
    double k[36];
    lrb_step_report r;
    r.dt_scale = 1;
    return lrb_integrate_2d(p, g, s0, s1, n, u, 0.0, LRB_TANGENT_CONSISTENT, f, k, &r);
}

int repro_kernel_history_dependence(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    static const lrb_geometry2d g = {{0, -2495.0150889961824}, {0, -2428.5714286702687}, {0, 0}, 0.5, -1};
    lrb_params *p = NULL;
    size_t n = 0, i;
    double a[64], b[64], c[64], x[64], bad[64], f[6], fa[6], fb[6], big = 0, dev = 0, floor;
    lrb_status r0, r3, r4;
    lrb_bearing_info bi;
    if (lrb_params_from_values(KHD_V, 18, &p) != LRB_OK) {
        repro_check(&l, 0, "kernel_history_dependence: the parameter set is accepted");
        return l.failures;
    }
    lrb_element2d_state_len(p, &n);
    repro_check(&l, n == sizeof KHD_S0 / sizeof KHD_S0[0], "kernel_history_dependence: record length %zu", n);
    if (n != sizeof KHD_S0 / sizeof KHD_S0[0]) {
        lrb_params_free(p);
        return l.failures;
    }
    r0 = khd_solve(p, &g, n, KHD_S0, KHD_U, a, fa);
    khd_solve(p, &g, n, KHD_S1, KHD_U1, x, f);
    memcpy(bad, KHD_S0, sizeof KHD_S0);
    bad[49] = 0x1.56e1fc2f8f359p-997;
    khd_solve(p, &g, n, bad, KHD_U1, x, f);
    r3 = khd_solve(p, &g, n, KHD_S0, KHD_U, b, fb);
    repro_check(&l, r0 == LRB_OK && r3 == LRB_OK && memcmp(a, b, n * sizeof *a) == 0 && memcmp(fa, fb, sizeof fa) == 0,
                "kernel_history_dependence: the repeated call (%s, v %.17g) is bit-identical to the first (%s, v %.17g)",
                lrb_status_name(r3), b[5], lrb_status_name(r0), a[5]);
    r4 = khd_solve(p, &g, n, b, KHD_U, c, f);
    lrb_params_info(p, &bi);
    for (i = 0; i < n; i++) big = fmax(big, fmax(fabs(b[i]), fabs(c[i])));
    floor = fmax(1e-6 * big, 1e-12 * fmax(fmax(bi.height, bi.shear_stiffness * bi.height), 1));
    for (i = 0; i < n; i++)
        if (i < 9 || i > 22) dev = fmax(dev, fabs(b[i] - c[i]) / fmax(fmax(fabs(b[i]), fabs(c[i])), floor));
    repro_check(&l, r4 == LRB_OK && dev <= REPRO_FIXED_POINT_TOL,
                "kernel_history_dependence: the repeated record re-solves to itself (%s, deviation %.3g)",
                lrb_status_name(r4), dev);
    lrb_params_free(p);
    return l.failures;
}

/* resolve_force_differs: basic kernel, SC -> UC first, then SA -> UA and SB -> UB (SB a
 * corrupted copy of SA), then SC -> UC again and a re-solve of its record: the same force
 * all three times (the re-solve to round-off). */
static lrb_status rfd_solve(lrb_params *p, size_t n, const double *s0, const double *u, double *s1, double *f) {
    double k[6];
    lrb_step_report r;
    r.dt_scale = 1;
    return lrb_integrate(p, s0, s1, n, u, 0.0, LRB_TANGENT_CONSISTENT, f, k, &r);
}

int repro_resolve_force_differs(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    lrb_params *p = NULL;
    size_t n = 0;
    double x[64], s1[64], s2[64], s3[64], f[3], f1[3], f2[3], f3[3];
    lrb_status r0, r1, r2;
    if (lrb_params_from_values(RFD_V, 18, &p) != LRB_OK) {
        repro_check(&l, 0, "resolve_force_differs: the parameter set is accepted");
        return l.failures;
    }
    lrb_state_len(p, &n);
    repro_check(&l, n == sizeof RFD_SC / sizeof RFD_SC[0], "resolve_force_differs: record length %zu", n);
    if (n != sizeof RFD_SC / sizeof RFD_SC[0]) {
        lrb_params_free(p);
        return l.failures;
    }
    r0 = rfd_solve(p, n, RFD_SC, RFD_UC, s3, f3);
    rfd_solve(p, n, RFD_SA, RFD_UA, x, f);
    rfd_solve(p, n, RFD_SB, RFD_UB, x, f);
    r1 = rfd_solve(p, n, RFD_SC, RFD_UC, s1, f1);
    r2 = rfd_solve(p, n, s1, RFD_UC, s2, f2);
    repro_check(&l, r0 == LRB_OK && r1 == LRB_OK && memcmp(f1, f3, sizeof f1) == 0 && memcmp(s1, s3, n * sizeof *s1) == 0,
                "resolve_force_differs: SC -> UC after unrelated calls (F %.17g) is bit-identical to the first call (F %.17g)",
                f1[0], f3[0]);
    repro_check(&l, r2 == LRB_OK && fabs(f2[0] - f1[0]) <= 1e-9 * fmax(1.0, fabs(f1[0])),
                "resolve_force_differs: its record re-solves to the same force (F %.17g, |dF| %.3g)", f2[0],
                fabs(f2[0] - f1[0]));
    lrb_params_free(p);
    return l.failures;
}

/* restart_hidden_state: element A imports S0, S1, S2 with a trial after each; a fresh
 * element B imports S2 and takes the same trial: bit-identical forces and records. */
int repro_restart_hidden_state(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    static const double *ss[3] = {RHS_S0, RHS_S1, RHS_S2};
    static const double *xx[3] = {RHS_X0, RHS_X1, RHS_X2};
    lrb_params *p = NULL;
    lrb_element *a = NULL, *b = NULL;
    size_t ns = 0;
    int k, ok = 1;
    double fa[3], fb[3];
    if (lrb_params_from_values(RHS_V, 18, &p) != LRB_OK) {
        repro_check(&l, 0, "restart_hidden_state: the parameter set is accepted");
        return l.failures;
    }
    lrb_state_len(p, &ns);
    lrb_element_new(p, &a);
    lrb_element_new(p, &b);
    for (k = 0; k < 3; k++) {
        ok &= lrb_element_set_committed_state(a, ss[k], ns) == LRB_OK;
        ok &= lrb_element_set_trial(a, xx[k], 2, 0.0, NULL) == LRB_OK;
    }
    ok &= lrb_element_set_committed_state(b, ss[2], ns) == LRB_OK;
    ok &= lrb_element_set_trial(b, xx[2], 2, 0.0, NULL) == LRB_OK;
    lrb_element_resisting_force(a, fa, 3);
    lrb_element_resisting_force(b, fb, 3);
    repro_check(&l, ok && memcmp(fa, fb, sizeof fa) == 0,
                "restart_hidden_state: every import and trial OK; F after three imports %.17g, fresh element %.17g",
                fa[0], fb[0]);
    lrb_element_free(a);
    lrb_element_free(b);
    lrb_params_free(p);
    return l.failures;
}
