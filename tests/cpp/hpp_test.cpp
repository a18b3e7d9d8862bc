// Test program of the C++ header include/lrb.hpp: every wrapper against the C call it
// wraps, bit for bit; error paths (an lrb::Error with the code and the message naming
// the argument); move semantics of the owning handles; the axial-load-controlled trial.
// Compiled twice by tests/build.rs, as C++17 (functions hpptest17_*) and as C++20
// (hpptest20_*, with the std::span overloads), -pedantic -Wall -Wextra -Werror, and
// driven from Rust (tests/tests/hpp_api.rs).
#include "lrb.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if __cplusplus >= 202002L
#define HPPTEST(name) hpptest20_##name
#else
#define HPPTEST(name) hpptest17_##name
#endif

static_assert(!std::is_copy_constructible<lrb::Params>::value, "Params is move-only");
static_assert(!std::is_copy_assignable<lrb::Element>::value, "Element is move-only");
static_assert(std::is_nothrow_move_constructible<lrb::Params>::value, "noexcept move");
static_assert(std::is_nothrow_move_assignable<lrb::Params>::value, "noexcept move");
static_assert(std::is_nothrow_move_constructible<lrb::Element>::value, "noexcept move");
static_assert(std::is_nothrow_move_assignable<lrb::Element>::value, "noexcept move");
static_assert(std::is_base_of<std::runtime_error, lrb::Error>::value, "Error is an exception");

namespace {

// A log of checks into a caller buffer, as the C test programs keep one.
struct Log {
    char *buf;
    std::size_t len;
    std::size_t used = 0;
    int failures = 0;
    int checks = 0;

    void say(const std::string &s) {
        if (buf == nullptr || used + 1 >= len) {
            return;
        }
        const std::size_t n = std::min(s.size(), len - used - 1);
        std::memcpy(buf + used, s.data(), n);
        used += n;
        buf[used] = '\0';
    }
    void check(bool ok, const std::string &what) {
        ++checks;
        if (!ok) {
            ++failures;
        }
        say(std::string(ok ? "ok   " : "FAIL ") + what + "\n");
    }
    // `body` throws an lrb::Error with status `want` whose message contains `needle`.
    template <class F> void throws(F body, lrb_status want, const char *needle, const std::string &what) {
        try {
            body();
            check(false, what + ": no exception");
        } catch (const lrb::Error &e) {
            const bool ok = e.status() == want && std::string(e.what()).find(needle) != std::string::npos;
            check(ok, what + ": " + e.name() + " \"" + e.what() + "\"");
        }
    }
};

bool same(const double *a, const double *b, std::size_t n) {
    return std::memcmp(a, b, n * sizeof(double)) == 0;
}
bool same(const std::vector<double> &a, const std::vector<double> &b) {
    return a.size() == b.size() && same(a.data(), b.data(), a.size());
}

lrb_geometry2d vertical2d(double h) {
    lrb_geometry2d g{};
    g.node_j[1] = h;
    g.shear_distance = 0.5;
    g.rotational_stiffness = -1.0;
    return g;
}

lrb_geometry3d vertical3d(double h) {
    lrb_geometry3d g{};
    g.node_j[2] = h;
    g.shear_distance = 0.5;
    g.rotational_stiffness = -1.0;
    g.torsional_stiffness = -1.0;
    return g;
}

} // namespace

namespace {

const char *const TOML = "[geometry]\n"
                         "outer_diameter = 700.0\n"
                         "inner_diameter = 150.0\n"
                         "rubber_layer_thickness = 8.0\n"
                         "rubber_layers = 25\n"
                         "shim_thickness = 3.0\n"
                         "[rubber]\n"
                         "shear_modulus = 0.0004\n"
                         "shape_factor = \"lead-filled\"\n"
                         "[lead]\n"
                         "stiffness = 9.0\n"
                         "alpha = 0.01\n"
                         "yield_displacement = 20.0\n";

void params_checks(Log &l) {
    lrb::Params p = lrb::Params::preset("thesis-lrb");
    lrb_params *raw = nullptr;
    lrb_params_preset("thesis-lrb", &raw);

    lrb_bearing_info ci{};
    lrb_params_info(raw, &ci);
    const lrb_bearing_info hi = p.info();
    l.check(std::memcmp(&ci, &hi, sizeof ci) == 0, "info() is lrb_params_info bit for bit");
    double cv[LRB_PARAM_VALUES_LEN];
    lrb_params_to_values(raw, cv, LRB_PARAM_VALUES_LEN);
    const auto hv = p.to_values();
    l.check(same(cv, hv.data(), LRB_PARAM_VALUES_LEN), "to_values() is lrb_params_to_values");
    l.check(lrb::Params::from_values(hv).to_values() == hv,
            "from_values(std::array) gives back the array");
    std::vector<double> vv(hv.begin(), hv.end());
    l.check(lrb::Params::from_values(vv).info().height == hi.height, "from_values(std::vector)");
    l.check(lrb::Params::from_values(lrb::In(cv, LRB_PARAM_VALUES_LEN)).to_values() == hv,
            "from_values(pointer, length)");
#if __cplusplus >= 202002L
    l.check(lrb::Params::from_values(std::span<const double>(vv)).to_values() == hv,
            "from_values(std::span) (C++20)");
#endif
    l.check(p.units() == "kN-mm-s", "units()");
    l.check(p.to_units("N-m-s").units() == "N-m-s", "to_units(\"N-m-s\").units()");

    const lrb::Record kinds[] = {lrb::Record::Bearing2d, lrb::Record::Bearing3d,
                                 lrb::Record::Element2d, lrb::Record::Element3d};
    lrb_status (*const lens[])(const lrb_params *, std::size_t *) = {
        lrb_state_len, lrb_state3d_len, lrb_element2d_state_len, lrb_element3d_state_len};
    lrb_status (*const inits[])(const lrb_params *, double *, std::size_t) = {
        lrb_state_init, lrb_state3d_init, lrb_element2d_state_init, lrb_element3d_state_init};
    for (int k = 0; k < 4; ++k) {
        std::size_t n = 0;
        lens[k](raw, &n);
        std::vector<double> c(n);
        inits[k](raw, c.data(), n);
        l.check(p.record_len(kinds[k]) == n && same(p.virgin_record(kinds[k]), c),
                "record_len and virgin_record of record kind " + std::to_string(k));
        std::vector<double> mine(n, 1.0);
        p.init_record(mine, kinds[k]);
        l.check(same(mine, c), "init_record into a caller buffer, kind " + std::to_string(k));
    }
    const lrb::Variable v = p.record_variable(7, lrb::Record::Bearing2d);
    const char *name = nullptr, *unit = nullptr, *desc = nullptr;
    std::size_t off = 0;
    lrb_state_variable(raw, 7, &name, &unit, &desc, &off);
    l.check(std::strcmp(v.name, name) == 0 && std::strcmp(v.unit, unit) == 0 && v.offset == off,
            std::string("record_variable(7) = ") + v.name);
    std::size_t zc = 0;
    lrb_element3d_state_offset(raw, "z_y", &zc);
    l.check(p.record_offset("z_y", lrb::Record::Element3d) == zc, "record_offset(z_y, 3-D)");

    const lrb::Params t = lrb::Params::from_toml(TOML);
    l.check(t.info().height == 25 * 8.0 + 24 * 3.0, "from_toml: H = N tr + (N - 1) ts");
    const std::string json = "{\"geometry\": {\"outer_diameter\": 700.0, \"inner_diameter\": 150.0,"
                             " \"rubber_layer_thickness\": 8.0, \"rubber_layers\": 25,"
                             " \"shim_thickness\": 3.0}, \"rubber\": {\"shear_modulus\": 0.0004,"
                             " \"shape_factor\": \"lead-filled\"}, \"lead\": {\"stiffness\": 9.0,"
                             " \"alpha\": 0.01, \"yield_displacement\": 20.0}}";
    l.check(lrb::Params::from_json(json).to_values() == t.to_values(), "from_json = from_toml");

    // error paths: the field named in the message
    l.throws([] { lrb::Params::from_toml("[geometry]\nouter_diametr = 700.0\n"); }, LRB_ERR_PARSE,
             "outer_diametr", "unknown TOML field");
    std::string bad = TOML;
    bad.replace(bad.find("shear_modulus = 0.0004"), 22, "shear_modulus = -0.0004");
    l.throws([&] { lrb::Params::from_toml(bad); }, LRB_ERR_INVALID_PARAMS, "shear_modulus",
             "negative shear modulus");
    auto neg = hv;
    neg[0] = -1.0;
    l.throws([&] { lrb::Params::from_values(neg); }, LRB_ERR_INVALID_PARAMS, "outer_diameter",
             "flat values with Do < 0");
    l.throws([&] { lrb::Params::from_values(lrb::In(cv, 5)); }, LRB_ERR_BAD_LENGTH, "",
             "flat values of length 5");
    l.throws([] { lrb::Params::preset("no-such-preset"); }, LRB_ERR_UNKNOWN_NAME, "no-such-preset",
             "unknown preset");
    l.throws([&] { p.record_offset("no_such_entry"); }, LRB_ERR_UNKNOWN_NAME, "no_such_entry",
             "unknown record entry");
    l.throws([&] { p.to_units("furlong"); }, LRB_ERR_INVALID_PARAMS, "units", "unknown units");
    try {
        lrb::Params::preset("nope");
    } catch (const lrb::Error &e) {
        l.check(!e.recoverable() && !e.report().has_value() &&
                    std::strcmp(e.name(), "LRB_ERR_UNKNOWN_NAME") == 0,
                "Error: not recoverable, no report, its name");
    }
    l.check(lrb::Error(LRB_ERR_NO_CONVERGENCE, "x").recoverable(),
            "Error(LRB_ERR_NO_CONVERGENCE) is recoverable");

    // move semantics
    const lrb_params *held = p.get();
    lrb::Params q = std::move(p);
    l.check(!p && q.get() == held, "move construction transfers the handle, source empty");
    lrb::Params r = lrb::Params::preset("thesis-elastomeric");
    r = std::move(q);
    l.check(!q && r.get() == held, "move assignment frees the old handle, takes the new");
    r = std::move(r);
    l.check(r.get() == held, "self-move keeps the handle");
    lrb_params *released = r.release();
    l.check(!r && released == held, "release gives up ownership");
    lrb_params_free(released);
    lrb_params_free(raw);
}

} // namespace

extern "C" int HPPTEST(params)(char *buf, std::size_t len) {
    Log l{buf, len};
    try {
        params_checks(l);
    } catch (const lrb::Error &e) {
        l.check(false, std::string("unexpected lrb::Error: ") + e.what());
    }
    l.say(std::to_string(l.failures) + " of " + std::to_string(l.checks) + " checks failed\n");
    return l.failures;
}

namespace {

// The C element and the C++ one driven through the same trials agree bit for bit in
// every output.
void compare_elements(Log &l, lrb::Element &h, lrb_element *c, const std::string &kind) {
    const std::size_t nf = lrb_element_force_len(c), ni = lrb_element_input_len(c);
    std::vector<double> f(nf), k(nf * ni), k0(nf * ni), s(lrb_element_state_len(c));
    lrb_element_resisting_force(c, f.data(), nf);
    lrb_element_tangent(c, k.data(), k.size());
    lrb_element_initial_tangent(c, k0.data(), k0.size());
    lrb_element_committed_state(c, s.data(), s.size());
    l.check(h.input_len() == ni && h.force_len() == nf && h.state_len() == s.size(),
            kind + ": lengths");
    l.check(same(h.resisting_force(), f), kind + ": resisting_force()");
    std::vector<double> mine(nf);
    h.resisting_force(mine);
    l.check(same(mine, f), kind + ": resisting_force(Out)");
    l.check(same(h.tangent(), k), kind + ": tangent()");
    l.check(same(h.initial_tangent(), k0), kind + ": initial_tangent()");
    l.check(same(h.committed_state(), s), kind + ": committed_state()");
    for (const char *name : {"P", "basicForce", "lateralStiffness", "state", "limitStates"}) {
        std::vector<double> buf(4096);
        std::size_t written = 0;
        lrb_element_response(c, lrb_response_id(name), buf.data(), buf.size(), &written);
        buf.resize(written);
        l.check(same(h.response(name), buf), kind + ": response(\"" + name + "\")");
    }
    const char *name = nullptr, *unit = nullptr, *desc = nullptr;
    std::size_t off = 0;
    lrb_element_state_variable(c, s.size() - 1, &name, &unit, &desc, &off);
    l.check(std::strcmp(h.state_variable(s.size() - 1).name, name) == 0,
            kind + ": state_variable(last) = " + name);
}

void element_checks(Log &l) {
    const lrb::Params p = lrb::Params::preset("thesis-lrb");
    const double h = p.info().height;

    // basic element: a short protocol, committed after every trial
    lrb::Element e = lrb::Element::basic(p);
    lrb_element *c = nullptr;
    lrb_element_new(p.get(), &c);
    const double us[] = {10.0, 40.0, 80.0, 30.0, -20.0};
    for (double u : us) {
        const double d[2] = {u, 0.9};
        lrb_step_report rc{};
        rc.dt_scale = 1.0;
        lrb_element_set_trial(c, d, 2, 0.0, &rc);
        const lrb_step_report rh = e.set_trial(d);
        l.check(std::memcmp(&rc, &rh, sizeof rc) == 0, "set_trial report = C report");
        lrb_element_commit(c);
        e.commit();
    }
    compare_elements(l, e, c, "basic");

    // restart: export, import into a fresh element, continue bit-identically
    lrb::Element r = lrb::Element::basic(p);
    r.set_committed_state(e.committed_state());
    const std::vector<double> d = {55.0, 1.0};
    e.set_trial(d);
    r.set_trial(d);
    l.check(same(e.resisting_force(), r.resisting_force()) && same(e.tangent(), r.tangent()),
            "restarted element continues bit for bit");
    e.revert_to_last_commit();
    lrb_element_revert_to_last_commit(c);
    compare_elements(l, e, c, "basic after revert");

    // the axial-load-controlled trial, against the C call
    const std::array<double, 2> in = {60.0, 0.0};
    double wc = 0.0;
    lrb_step_report rc{};
    rc.dt_scale = 1.0;
    lrb_element_set_trial_axial_load(c, in.data(), 2, 1, 178.0, 0.0, &rc, &wc);
    const lrb::AxialTrial t = e.set_trial_axial_load(in, 1, 178.0);
    l.check(t.value == wc && std::memcmp(&t.report, &rc, sizeof rc) == 0,
            "set_trial_axial_load: the C call's w and report");
    l.check(std::fabs(e.response("P")[0] - 178.0) <= 1e-9, "set_trial_axial_load holds P");
    compare_elements(l, e, c, "basic axial-load trial");
    try {
        e.set_trial_axial_load(in, 1, -1.0e4);
        l.check(false, "more tension than the plateau: no exception");
    } catch (const lrb::Error &err) {
        l.check(err.status() == LRB_ERR_INVALID_ARGUMENT && !err.recoverable() &&
                    std::string(err.what()).find("cavitation plateau") != std::string::npos &&
                    err.report().has_value() && err.report()->dt_scale < 1.0,
                std::string("axial load past the plateau: ") + err.what());
    }
    l.check(e.status() == LRB_ERR_INVALID_ARGUMENT, "the failure is the sticky status");
    l.throws([&] { e.commit(); }, LRB_ERR_TRIAL_FAILED, "", "commit after the failed trial");
    e.revert_to_start();
    l.check(e.status() == LRB_OK, "revert_to_start clears it");

    // error paths of the element
    l.throws([&] { e.set_trial(std::vector<double>{1.0, 2.0, 3.0}); }, LRB_ERR_BAD_LENGTH, "input",
             "set_trial with 3 inputs");
    try {
        e.set_trial(std::vector<double>{1.0, 2.0, 3.0});
    } catch (const lrb::Error &err) {
        l.check(!err.report().has_value(), "a refused argument carries no report");
    }
    try {
        e.set_trial(std::vector<double>{NAN, 0.5});
        l.check(false, "NaN input: no exception");
    } catch (const lrb::Error &err) {
        l.check(err.status() == LRB_ERR_NON_FINITE &&
                    std::string(err.what()).find("input[0]") != std::string::npos &&
                    err.report().has_value() && err.report()->dt_scale < 1.0,
                std::string("NaN input, report written: ") + err.what());
    }
    l.throws([&] { e.response("noSuchResponse"); }, LRB_ERR_UNKNOWN_NAME, "noSuchResponse",
             "unknown response name");
    l.throws([&] { e.set_committed_state(std::vector<double>(3)); }, LRB_ERR_BAD_LENGTH, "state",
             "import of a record of length 3");
    l.throws([&] { e.resisting_force(lrb::Out()); }, LRB_ERR_NULL_ARGUMENT, "force",
             "resisting_force into an empty span");

    // two-node elements against the C handles
    const lrb_geometry2d g2 = vertical2d(h);
    lrb::Element e2 = lrb::Element::frame2d(p, g2);
    lrb_element *c2 = nullptr;
    lrb_element_new_2d(p.get(), &g2, &c2);
    const double ug2[6] = {0.0, 0.0, 0.0, 35.0, -0.8, 0.001};
    lrb_element_set_trial(c2, ug2, 6, 0.0, nullptr);
    e2.set_trial(ug2);
    compare_elements(l, e2, c2, "2-D");
    const std::array<double, 6> in2 = {0.0, 0.0, 0.0, 35.0, 0.0, 0.0};
    lrb_element_set_trial_axial_load(c2, in2.data(), 6, 4, 178.0, 0.0, nullptr, &wc);
    l.check(e2.set_trial_axial_load(in2, 4, 178.0).value == wc, "2-D axial-load trial = C");
    compare_elements(l, e2, c2, "2-D axial-load trial");
    const lrb_geometry3d g3 = vertical3d(h);
    lrb::Element e3 = lrb::Element::frame3d(p, g3);
    lrb_element *c3 = nullptr;
    lrb_element_new_3d(p.get(), &g3, &c3);
    std::vector<double> ug3(12, 0.0);
    ug3[6] = 30.0;
    ug3[7] = -10.0;
    ug3[8] = -0.8;
    lrb_element_set_trial(c3, ug3.data(), 12, 0.0, nullptr);
    e3.set_trial(ug3);
    compare_elements(l, e3, c3, "3-D");
    lrb_geometry3d bad = g3;
    bad.shear_distance = 1.5;
    l.throws([&] { lrb::Element::frame3d(p, bad); }, LRB_ERR_INVALID_ARGUMENT, "shear_distance",
             "3-D element with shear_distance 1.5");

    // move semantics
    lrb_element *held = e3.get();
    lrb::Element m = std::move(e3);
    l.check(!e3 && m.get() == held, "Element move construction");
    m = std::move(e2);
    l.check(!e2 && m.get() != held && m.input_len() == 6, "Element move assignment");
    lrb::Element gone = std::move(m);
    l.check(!m && gone, "moved again");
    lrb_element *const mine = gone.get();
    lrb_element *const released = gone.release();
    l.check(!gone && released == mine && lrb_element_input_len(released) == 6,
            "Element::release gives up ownership of a live handle");
    lrb_element_free(released);
    lrb_element_free(c3);
    lrb_element_free(c2);
    lrb_element_free(c);
}

} // namespace

extern "C" int HPPTEST(element)(char *buf, std::size_t len) {
    Log l{buf, len};
    try {
        element_checks(l);
    } catch (const lrb::Error &e) {
        l.check(false, std::string("unexpected lrb::Error: ") + e.what());
    }
    l.say(std::to_string(l.failures) + " of " + std::to_string(l.checks) + " checks failed\n");
    return l.failures;
}

namespace {

void kernel_checks(Log &l) {
    const lrb::Params p = lrb::Params::preset("thesis-lrb");
    const double h = p.info().height;
    const std::size_t n = p.record_len();

    // basic kernel, two buffers and in place, against lrb_integrate
    std::vector<double> s0 = p.virgin_record(), s1(n), c0 = s0, c1(n), sp = s0;
    for (double u : {15.0, 45.0, -10.0}) {
        const std::array<double, 2> d = {u, 0.9};
        std::array<double, 3> f{}, fc{}, fp{};
        std::array<double, 6> k{}, kc{}, kp{};
        lrb_step_report rc{};
        rc.dt_scale = 1.0;
        lrb_integrate(p.get(), c0.data(), c1.data(), n, d.data(), 0.0, LRB_TANGENT_CONSISTENT,
                      fc.data(), kc.data(), &rc);
        const lrb_step_report rh =
            lrb::integrate(p, s0, s1, d, 0.0, LRB_TANGENT_CONSISTENT, f, k);
        lrb::integrate_in_place(p, sp, d, 0.0, LRB_TANGENT_CONSISTENT, fp, kp);
        l.check(f == fc && k == kc && same(s1, c1) && std::memcmp(&rh, &rc, sizeof rc) == 0,
                "integrate = lrb_integrate at u = " + std::to_string(u));
        l.check(fp == fc && kp == kc && same(sp, c1), "integrate_in_place = lrb_integrate");
        s0 = s1;
        c0 = c1;
    }
    std::array<double, 3> f{};
    lrb::integrate(p, s0, s1, std::array<double, 2>{5.0, 0.5}, 0.0, LRB_TANGENT_NONE, f, lrb::Out());
    l.check(std::isfinite(f[1]), "integrate with LRB_TANGENT_NONE and no tangent span");
    double k0[6];
    lrb_initial_tangent(p.get(), k0);
    l.check(same(lrb::initial_tangent(p).data(), k0, 6), "initial_tangent = C");
    std::array<double, 2> f2{};
    std::array<double, 6> k{};
    l.throws([&] { lrb::integrate(p, s0, s1, std::array<double, 2>{1, 1}, 0.0, LRB_TANGENT_CONSISTENT, f2, k); },
             LRB_ERR_BAD_LENGTH, "force", "integrate with a force span of 2");
    std::vector<double> short1(n - 1);
    l.throws([&] { lrb::integrate(p, s0, short1, std::array<double, 2>{1, 1}, 0.0, LRB_TANGENT_CONSISTENT, f, k); },
             LRB_ERR_BAD_LENGTH, "state1", "integrate with a short state1");
    l.throws([&] { lrb::integrate(p, s0, s1, std::vector<double>{1.0}, 0.0, LRB_TANGENT_CONSISTENT, f, k); },
             LRB_ERR_BAD_LENGTH, "deformation", "integrate with one deformation");
    try {
        lrb::integrate(p, s0, s1, std::array<double, 2>{NAN, 1.0}, 0.0, LRB_TANGENT_CONSISTENT, f, k);
        l.check(false, "NaN deformation: no exception");
    } catch (const lrb::Error &e) {
        l.check(e.status() == LRB_ERR_NON_FINITE && std::string(e.what()).find("deformation") != std::string::npos,
                std::string("NaN deformation: ") + e.what());
    }

    // 2-D kernel against lrb_integrate_2d
    const lrb_geometry2d g2 = vertical2d(h);
    const std::size_t n2 = p.record_len(lrb::Record::Element2d);
    std::vector<double> a0 = p.virgin_record(lrb::Record::Element2d), a1(n2), b1(n2), ap = a0;
    const std::array<double, 6> ug2 = {0.0, 0.0, 0.0, 25.0, -0.7, 0.002};
    std::array<double, 6> fa{}, fb{}, fpp{};
    std::array<double, 36> ka{}, kb{}, kpp{};
    lrb_step_report r2{};
    r2.dt_scale = 1.0;
    l.check(lrb_integrate_2d(p.get(), &g2, a0.data(), b1.data(), n2, ug2.data(), 0.0,
                             LRB_TANGENT_CONSISTENT, fb.data(), kb.data(), &r2) == LRB_OK,
            "lrb_integrate_2d");
    lrb::integrate_2d(p, g2, a0, a1, ug2, 0.0, LRB_TANGENT_CONSISTENT, fa, ka);
    lrb::integrate_2d_in_place(p, g2, ap, ug2, 0.0, LRB_TANGENT_CONSISTENT, fpp, kpp);
    l.check(fa == fb && ka == kb && same(a1, b1) && fpp == fb && kpp == kb && same(ap, b1),
            "integrate_2d and _in_place = lrb_integrate_2d");
    double k2[36];
    lrb_initial_tangent_2d(p.get(), &g2, k2);
    l.check(same(lrb::initial_tangent_2d(p, g2).data(), k2, 36), "initial_tangent_2d = C");
    l.throws([&] { lrb::integrate_2d(p, g2, a0, a1, ug2, 0.0, LRB_TANGENT_CONSISTENT, fa, k); },
             LRB_ERR_BAD_LENGTH, "stiffness", "integrate_2d with a stiffness span of 6");

    // 3-D kernel against lrb_integrate_3d
    const lrb_geometry3d g3 = vertical3d(h);
    const std::size_t n3 = p.record_len(lrb::Record::Element3d);
    std::vector<double> t0 = p.virgin_record(lrb::Record::Element3d), t1(n3), u1(n3), tp = t0;
    std::array<double, 12> ug3{};
    ug3[6] = 20.0;
    ug3[7] = 12.0;
    ug3[8] = -0.8;
    std::array<double, 12> ft{}, fu{}, fq{};
    std::vector<double> kt(144), ku(144), kq(144);
    lrb_step_report r3{};
    r3.dt_scale = 1.0;
    l.check(lrb_integrate_3d(p.get(), &g3, t0.data(), u1.data(), n3, ug3.data(), 0.0,
                             LRB_TANGENT_CONSISTENT, fu.data(), ku.data(), &r3) == LRB_OK,
            "lrb_integrate_3d");
    lrb::integrate_3d(p, g3, t0, t1, ug3, 0.0, LRB_TANGENT_CONSISTENT, ft, kt);
    lrb::integrate_3d_in_place(p, g3, tp, ug3, 0.0, LRB_TANGENT_CONSISTENT, fq, kq);
    l.check(ft == fu && same(kt, ku) && same(t1, u1) && fq == fu && same(kq, ku) && same(tp, u1),
            "integrate_3d and _in_place = lrb_integrate_3d");
    double k3[144];
    lrb_initial_tangent_3d(p.get(), &g3, k3);
    l.check(same(lrb::initial_tangent_3d(p, g3).data(), k3, 144), "initial_tangent_3d = C");
    l.check(lrb::abi_matches() && std::strcmp(lrb::version(), lrb_version()) == 0,
            "abi_matches and version");
}

} // namespace

extern "C" int HPPTEST(kernels)(char *buf, std::size_t len) {
    Log l{buf, len};
    try {
        kernel_checks(l);
    } catch (const lrb::Error &e) {
        l.check(false, std::string("unexpected lrb::Error: ") + e.what());
    }
    l.say(std::to_string(l.failures) + " of " + std::to_string(l.checks) + " checks failed\n");
    return l.failures;
}

// The thesis protocol through lrb::Element (basic), forces (F, P, M) per step, for the
// Rust runner to compare with the core bit for bit; returns 0 or the status thrown.
extern "C" int HPPTEST(protocol)(const double *u, const double *w, std::size_t n, double *force) {
    try {
        lrb::Element e = [] {
            const lrb::Params p = lrb::Params::preset("thesis-lrb");
            return lrb::Element::basic(p); // the element outlives its Params object
        }();
        for (std::size_t i = 0; i < n; ++i) {
            const double d[2] = {u[i], w[i]};
            e.set_trial(d);
            e.resisting_force(lrb::Out(force + 3 * i, 3));
            e.commit();
        }
        return 0;
    } catch (const lrb::Error &err) {
        return err.status();
    }
}
