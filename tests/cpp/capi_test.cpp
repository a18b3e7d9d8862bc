// C++17 test program of the lrb C API: RAII wrappers, exceptions built on the status
// codes, and the stateless kernel called from several std::threads at once on disjoint
// buffers. Compiled with -std=c++17 -pedantic -Wall -Wextra -Werror against the committed
// include/lrb.h (tests/build.rs) and driven from Rust (tests/tests/cpp_api.rs).
#include "lrb.h"

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

static_assert(std::is_same<lrb_status, std::int32_t>::value, "lrb_status is int32_t");
static_assert(std::is_same<lrb_tangent_kind, std::int32_t>::value, "enum inputs are int32_t");
static_assert(sizeof(lrb_step_report) == 32, "lrb_step_report layout is frozen");
static_assert(offsetof(lrb_step_report, dt_scale) == 0, "dt_scale is the first field");
static_assert(offsetof(lrb_step_report, limits) == 28, "limits is the last field");
static_assert(LRB_STATE_FIXED_LEN == 26 && LRB_STATE3D_FIXED_LEN == 54,
              "the fixed parts of the records");
static_assert(LRB_TANGENT_CONSISTENT == 4 && LRB_TANGENT_ELASTIC == 1 && LRB_TANGENT_NONE == 0,
              "MGIS numbering");

namespace {

struct ParamsDeleter {
    void operator()(lrb_params *p) const noexcept { lrb_params_free(p); }
};
struct ElementDeleter {
    void operator()(lrb_element *e) const noexcept { lrb_element_free(e); }
};
using Params = std::unique_ptr<lrb_params, ParamsDeleter>;
using ElementPtr = std::unique_ptr<lrb_element, ElementDeleter>;

std::string last_error() {
    const std::size_t n = lrb_last_error_message(nullptr, 0);
    std::string s(n + 1, '\0');
    lrb_last_error_message(&s[0], s.size());
    s.resize(n);
    return s;
}

class Error : public std::runtime_error {
  public:
    Error(lrb_status s, const std::string &msg) : std::runtime_error(msg), status_(s) {}
    lrb_status status() const noexcept { return status_; }
    bool recoverable() const noexcept { return lrb_status_is_recoverable(status_); }

  private:
    lrb_status status_;
};

void ok(lrb_status s) {
    if (s != LRB_OK) {
        throw Error(s, last_error());
    }
}

Params preset(const char *name) {
    lrb_params *p = nullptr;
    ok(lrb_params_preset(name, &p));
    return Params(p);
}

// A record of the layout whose length `query` gives for `p` (the length depends on the
// parameters).
std::vector<double> record(const lrb_params *p, lrb_status (*query)(const lrb_params *,
                                                                    std::size_t *)) {
    std::size_t n = 0;
    ok(query(p, &n));
    return std::vector<double>(n);
}

class Element {
  public:
    explicit Element(const lrb_params *p) {
        lrb_element *e = nullptr;
        ok(lrb_element_new(p, &e));
        e_.reset(e);
    }
    void set_trial(double u, double w) {
        const std::array<double, LRB_BASIC_INPUT_LEN> d{u, w};
        ok(lrb_element_set_trial(e_.get(), d.data(), d.size(), 0.0, nullptr));
    }
    std::array<double, LRB_BASIC_FORCE_LEN> force() const {
        std::array<double, LRB_BASIC_FORCE_LEN> f{};
        ok(lrb_element_resisting_force(e_.get(), f.data(), f.size()));
        return f;
    }
    void commit() { ok(lrb_element_commit(e_.get())); }
    void revert() { ok(lrb_element_revert_to_last_commit(e_.get())); }
    lrb_status status() const { return lrb_element_status(e_.get()); }

  private:
    ElementPtr e_;
};

} // namespace

extern "C" int cpptest_handle(const double *u, const double *w, std::size_t n, double *force) {
    try {
        auto p = preset("thesis-lrb");
        Element e(p.get());
        p.reset(); // the element keeps its own reference to the parameters
        for (std::size_t i = 0; i < n; ++i) {
            e.set_trial(u[i], w[i]);
            const auto f = e.force();
            std::memcpy(force + 3 * i, f.data(), sizeof f);
            e.commit();
        }
        return 0;
    } catch (const Error &err) {
        return err.status();
    }
}

// The 3-D kernel with std::vector buffers (a vertical bearing along global Z of height
// `height`): the host owns the two-node record, sized by lrb_element3d_state_len.
extern "C" int cpptest_kernel_3d(double height, const double *ug, std::size_t n, double *force) {
    lrb_params *raw = nullptr;
    if (lrb_params_preset("thesis-lrb", &raw) != LRB_OK) {
        return -1;
    }
    std::unique_ptr<lrb_params, void (*)(lrb_params *)> p(raw, lrb_params_free);
    lrb_geometry3d g{};
    g.node_j[2] = height;
    g.shear_distance = 0.5;
    g.rotational_stiffness = -1.0;
    g.torsional_stiffness = -1.0;
    std::size_t len = 0;
    if (lrb_element3d_state_len(p.get(), &len) != LRB_OK) {
        return -2;
    }
    std::vector<double> s0(len), s1(len);
    std::vector<double> k(LRB_FRAME3D_TANGENT_LEN);
    lrb_status rc = lrb_element3d_state_init(p.get(), s0.data(), s0.size());
    for (std::size_t i = 0; rc == LRB_OK && i < n; ++i) {
        lrb_step_report rep{};
        rep.dt_scale = 1.0;
        rc = lrb_integrate_3d(p.get(), &g, s0.data(), s1.data(), s0.size(),
                              ug + LRB_FRAME3D_DOF * i, 0.0, LRB_TANGENT_CONSISTENT,
                              force + LRB_FRAME3D_DOF * i, k.data(), &rep);
        s0.swap(s1);
    }
    return rc;
}

extern "C" int cpptest_threads(const double *u, const double *w, std::size_t n,
                               const double *ref_state, int threads) {
    Params p;
    std::size_t len = 0;
    try {
        p = preset("thesis-lrb");
        len = record(p.get(), lrb_state_len).size();
    } catch (const Error &) {
        return 1000;
    }
    std::atomic<int> failures{0};
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k) {
        pool.emplace_back([&, k] {
            // Disjoint buffers per thread; the parameters are shared.
            std::vector<double> s0(len), s1(len);
            if (lrb_state_init(p.get(), s0.data(), s0.size()) != LRB_OK) {
                ++failures;
                return;
            }
            for (std::size_t i = 0; i < n; ++i) {
                const double d[2] = {u[i], w[i]};
                double f[3], t[6];
                lrb_step_report rep{};
                rep.dt_scale = 1.0;
                if (lrb_integrate(p.get(), s0.data(), s1.data(), s0.size(), d, 0.0,
                                  LRB_TANGENT_CONSISTENT, f, t, &rep) != LRB_OK) {
                    ++failures;
                    return;
                }
                s0.swap(s1); // commit
                if (std::memcmp(s0.data(), ref_state + len * i, len * sizeof(double)) != 0) {
                    ++failures;
                    return;
                }
                if (i % 97 == 0) {
                    // Each thread's last error message is its own.
                    const double dt = -1.0 - k;
                    if (lrb_integrate(p.get(), s0.data(), s1.data(), s0.size(), d, dt,
                                      LRB_TANGENT_CONSISTENT, f, t, &rep) !=
                        LRB_ERR_INVALID_ARGUMENT) {
                        ++failures;
                    }
                    std::this_thread::yield();
                    const std::string want = "= " + std::to_string(static_cast<int>(dt)) + " ";
                    if (last_error().find(want) == std::string::npos) {
                        ++failures;
                    }
                }
            }
        });
    }
    for (auto &t : pool) {
        t.join();
    }
    return failures.load();
}

extern "C" int cpptest_errors(char *log, std::size_t log_len) {
    std::string out;
    int failures = 0;
    auto check = [&](bool cond, const char *what) {
        out += (cond ? "ok   " : "FAIL ");
        out += what;
        out += '\n';
        failures += cond ? 0 : 1;
    };
    try {
        preset("no-such-preset");
        check(false, "unknown preset throws");
    } catch (const Error &e) {
        check(e.status() == LRB_ERR_UNKNOWN_NAME && !e.recoverable(), "unknown preset throws");
        check(std::string(e.what()).find("no-such-preset") != std::string::npos,
              "message names the preset");
    }
    try {
        auto p = preset("thesis-lrb");
        Element e(p.get());
        e.set_trial(20.0, 0.9);
        e.commit();
        const auto before = e.force();
        e.set_trial(0.0, -3.0); // 3 mm of uplift: tension, solved
        check(e.force()[1] < 0.0, "tension trial: P < 0");
        e.revert();
        try {
            e.set_trial(1.0e5, -1000.0); // 100 m sideways, 1 m up: outside the model's range
            check(false, "hopeless trial throws");
        } catch (const Error &err) {
            check(err.status() == LRB_ERR_OUT_OF_RANGE && !err.recoverable(),
                  "hopeless trial throws a non-recoverable out-of-range error");
            check(e.status() == err.status(), "sticky status holds it");
        }
        check(e.force() == before, "forces unchanged after the failed trial");
        e.revert();
        check(e.status() == LRB_OK, "revert clears the status");
        const double bad[2] = {1.0, 0.9};
        double f[3], t[6];
        lrb_step_report rep{};
        rep.dt_scale = 1.0;
        std::vector<double> s0 = record(p.get(), lrb_state_len), s1(s0.size());
        ok(lrb_state_init(p.get(), s0.data(), s0.size()));
        const lrb_status s =
            lrb_integrate(p.get(), s0.data(), s1.data(), s0.size(), bad, 0.0, 3, f, t, &rep);
        check(s == LRB_ERR_UNKNOWN_ENUM, "tangent kind 3 is rejected");
        try {
            ok(lrb_integrate(p.get(), s0.data(), s1.data(), s0.size() - 1, bad, 0.0,
                             LRB_TANGENT_CONSISTENT, f, t, &rep));
            check(false, "a short record throws");
        } catch (const Error &err) {
            check(err.status() == LRB_ERR_BAD_LENGTH && !err.recoverable(),
                  "a short record throws LRB_ERR_BAD_LENGTH");
            check(std::string(err.what()).find("expected " + std::to_string(s0.size())) !=
                      std::string::npos,
                  "its message gives the length expected");
        }
        check(lrb_debug_panic() == LRB_ERR_PANIC, "a panic is caught in C++ too");
        check(last_error().find("deliberate panic") != std::string::npos, "panic message");
    } catch (const Error &err) {
        check(false, err.what());
    }
    if (log != nullptr && log_len > 0) {
        const std::size_t n = out.size() < log_len - 1 ? out.size() : log_len - 1;
        std::memcpy(log, out.data(), n);
        log[n] = '\0';
    }
    return failures;
}
