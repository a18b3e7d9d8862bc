// lrb.hpp -- header-only C++17 interface over the C ABI of liblrb (include/lrb.h).
//
// What it adds to the C calls, and nothing else (no new exported symbols; every call is
// one C call, so results are the C API's bit for bit; docs/ffi.md, "C++ header"):
//  * lrb::Params and lrb::Element: owning RAII handles, move-only with noexcept moves;
//  * lrb::Error (a std::runtime_error): thrown for every status but LRB_OK, carrying the
//    code, the calling thread's message (lrb_last_error_message), whether cutting the
//    step may help (lrb_status_is_recoverable) and, where the call wrote one, the step
//    report (its dt_scale says by how much to cut);
//  * lrb::Span<T>: a pointer+length view made from std::vector, std::array, C arrays
//    or (C++20) std::span, whose length is checked against what the C call needs before
//    the call (an Error with LRB_ERR_BAD_LENGTH naming the argument, never an overrun);
//  * responses by name, committed-state export/import as std::vector<double>, and thin
//    wrappers of the stateless kernels (lrb::integrate, ...) on caller-owned records.
//
// Everything is in namespace lrb; the C names stay available. Link as for lrb.h.
#ifndef LRB_HPP
#define LRB_HPP

#include "lrb.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>
#if __cplusplus >= 202002L
#include <span>
#endif

namespace lrb {

// The calling thread's last error message (lrb_last_error_message), as a string.
inline std::string last_error_message() {
    const std::size_t n = lrb_last_error_message(nullptr, 0);
    std::string s(n + 1, '\0');
    lrb_last_error_message(&s[0], s.size());
    s.resize(n);
    return s;
}

// A failed call: its status code, the message the library stored for this thread, and
// the step report where the failed call wrote one (state determinations).
class Error : public std::runtime_error {
  public:
    Error(lrb_status status, const std::string &message,
          std::optional<lrb_step_report> report = std::nullopt)
        : std::runtime_error(message), status_(status), report_(report) {}
    // The LRB_ERR_* code.
    lrb_status status() const noexcept { return status_; }
    // Its name, e.g. "LRB_ERR_NO_CONVERGENCE".
    const char *name() const noexcept { return lrb_status_name(status_); }
    // True when cutting the step and retrying from the committed state may succeed.
    bool recoverable() const noexcept { return lrb_status_is_recoverable(status_); }
    // The step report of the failed state determination, if the call wrote one.
    const std::optional<lrb_step_report> &report() const noexcept { return report_; }

  private:
    lrb_status status_;
    std::optional<lrb_step_report> report_;
};

namespace detail {
// A report to pass in: `dt_scale_in`, and a sentinel the library overwrites whenever it
// writes the report (it never reports this many sub-steps).
inline lrb_step_report report_in(double dt_scale_in) noexcept {
    lrb_step_report r{};
    r.dt_scale = dt_scale_in;
    r.substeps = ~0u;
    return r;
}
// The report of a failed call, if the library wrote it (a failed state determination;
// an argument refused before it leaves the report unwritten).
inline std::optional<lrb_step_report> written(lrb_status s, const lrb_step_report &r) noexcept {
    if (s != LRB_OK && r.substeps != ~0u) {
        return r;
    }
    return std::nullopt;
}
// Throws lrb::Error for a status other than LRB_OK, with this thread's message.
inline void check(lrb_status s, std::optional<lrb_step_report> report = std::nullopt) {
    if (s != LRB_OK) {
        throw Error(s, last_error_message(), report);
    }
}
} // namespace detail

// A view of `size()` contiguous T (pointer and length), the C calls' buffer arguments.
// Made from a pointer and a length, a std::vector, a std::array, a C array or, in C++20,
// a std::span; it does not own the values.
template <class T> class Span {
  public:
    using value_type = std::remove_const_t<T>;
    constexpr Span() noexcept = default;
    constexpr Span(T *data, std::size_t size) noexcept : data_(data), size_(size) {}
    template <std::size_t N> constexpr Span(T (&a)[N]) noexcept : data_(a), size_(N) {}
    template <std::size_t N>
    constexpr Span(std::array<value_type, N> &a) noexcept : data_(a.data()), size_(N) {}
    template <std::size_t N, class U = T, class = std::enable_if_t<std::is_const<U>::value>>
    constexpr Span(const std::array<value_type, N> &a) noexcept : data_(a.data()), size_(N) {}
    Span(std::vector<value_type> &v) noexcept : data_(v.data()), size_(v.size()) {}
    template <class U = T, class = std::enable_if_t<std::is_const<U>::value>>
    Span(const std::vector<value_type> &v) noexcept : data_(v.data()), size_(v.size()) {}
#if __cplusplus >= 202002L
    template <std::size_t E>
    constexpr Span(std::span<T, E> s) noexcept : data_(s.data()), size_(s.size()) {}
#endif
    constexpr T *data() const noexcept { return data_; }
    constexpr std::size_t size() const noexcept { return size_; }
    constexpr bool empty() const noexcept { return size_ == 0; }
    constexpr T &operator[](std::size_t i) const noexcept { return data_[i]; }
    constexpr T *begin() const noexcept { return data_; }
    constexpr T *end() const noexcept { return data_ + size_; }

  private:
    T *data_ = nullptr;
    std::size_t size_ = 0;
};

// Read-only doubles (inputs, committed records).
using In = Span<const double>;
// Writable doubles (outputs, trial records).
using Out = Span<double>;

namespace detail {
// The length check of a fixed-length C argument: LRB_ERR_BAD_LENGTH naming `arg`.
inline void need(const char *func, const char *arg, std::size_t len, std::size_t want) {
    if (len != want) {
        throw Error(LRB_ERR_BAD_LENGTH, std::string(func) + ": argument `" + arg +
                                            "` has length " + std::to_string(len) + ", needs " +
                                            std::to_string(want));
    }
}
// The data pointer of an optional output: NULL for an empty span (the C call then does
// not write it), else it must have length `want`.
inline double *optional_out(const char *func, const char *arg, Out s, std::size_t want) {
    if (s.empty()) {
        return nullptr;
    }
    need(func, arg, s.size(), want);
    return s.data();
}
} // namespace detail

// One entry of a record layout (lrb_state_variable and friends). The strings are static
// or owned by the handle that described them.
struct Variable {
    const char *name;
    const char *unit;
    const char *description;
    std::size_t offset;
};

// The four record layouts of a parameter set: the 2-D and 3-D bearing records (the
// kernels lrb_integrate, lrb_integrate_3d's bearing part) and the two-node element
// records (lrb_integrate_2d, lrb_integrate_3d; lrb::Element of that kind).
enum class Record { Bearing2d, Bearing3d, Element2d, Element3d };

namespace detail {
struct RecordCalls {
    lrb_status (*len)(const lrb_params *, std::size_t *);
    lrb_status (*variable)(const lrb_params *, std::size_t, const char **, const char **,
                           const char **, std::size_t *);
    lrb_status (*offset)(const lrb_params *, const char *, std::size_t *);
    lrb_status (*init)(const lrb_params *, double *, std::size_t);
};
inline RecordCalls record_calls(Record r) noexcept {
    switch (r) {
    case Record::Bearing3d:
        return {lrb_state3d_len, lrb_state3d_variable, lrb_state3d_offset, lrb_state3d_init};
    case Record::Element2d:
        return {lrb_element2d_state_len, lrb_element2d_state_variable,
                lrb_element2d_state_offset, lrb_element2d_state_init};
    case Record::Element3d:
        return {lrb_element3d_state_len, lrb_element3d_state_variable,
                lrb_element3d_state_offset, lrb_element3d_state_init};
    case Record::Bearing2d:
    default:
        return {lrb_state_len, lrb_state_variable, lrb_state_offset, lrb_state_init};
    }
}
} // namespace detail

// Validated bearing parameters (owning lrb_params). Move-only; the moved-from object is
// empty (get() == nullptr). Elements keep their own reference, so a Params may be
// destroyed while elements made from it live.
class Params {
  public:
    // Takes ownership of a handle from the C API (NULL gives an empty object).
    explicit Params(lrb_params *p) noexcept : p_(p) {}
    Params(Params &&o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
    Params &operator=(Params &&o) noexcept {
        if (this != &o) {
            lrb_params_free(p_);
            p_ = std::exchange(o.p_, nullptr);
        }
        return *this;
    }
    Params(const Params &) = delete;
    Params &operator=(const Params &) = delete;
    ~Params() { lrb_params_free(p_); }

    // A built-in set, "thesis-lrb" or "thesis-elastomeric" (lrb_params_preset).
    static Params preset(const char *name) {
        lrb_params *p = nullptr;
        detail::check(lrb_params_preset(name, &p));
        return Params(p);
    }
    // From TOML text (lrb_params_from_toml): unknown fields and violated limits throw.
    static Params from_toml(std::string_view text) {
        lrb_params *p = nullptr;
        detail::check(lrb_params_from_toml(text.data(), text.size(), &p));
        return Params(p);
    }
    // From JSON text (lrb_params_from_json).
    static Params from_json(std::string_view text) {
        lrb_params *p = nullptr;
        detail::check(lrb_params_from_json(text.data(), text.size(), &p));
        return Params(p);
    }
    // From the flat array of LRB_PARAM_VALUES_LEN (18) or LRB_PARAM_VALUES_LEN_NO_LEAD (12)
    // doubles (lrb_params_from_values).
    static Params from_values(In values) {
        lrb_params *p = nullptr;
        detail::check(lrb_params_from_values(values.data(), values.size(), &p));
        return Params(p);
    }

    // The flat array (lrb_params_to_values).
    std::array<double, LRB_PARAM_VALUES_LEN> to_values() const {
        std::array<double, LRB_PARAM_VALUES_LEN> v{};
        detail::check(lrb_params_to_values(p_, v.data(), v.size()));
        return v;
    }
    // A copy in another unit system, e.g. "N-m-s" (lrb_params_to_units).
    Params to_units(const char *units) const {
        lrb_params *p = nullptr;
        detail::check(lrb_params_to_units(p_, units, &p));
        return Params(p);
    }
    // The unit system's name (lrb_params_units).
    std::string units() const {
        const char *u = nullptr;
        detail::check(lrb_params_units(p_, &u));
        return u;
    }
    // Derived quantities (lrb_params_info).
    lrb_bearing_info info() const {
        lrb_bearing_info i{};
        detail::check(lrb_params_info(p_, &i));
        return i;
    }

    // Length of a record of kind `r` for these parameters (lrb_state_len, ...).
    std::size_t record_len(Record r = Record::Bearing2d) const {
        std::size_t n = 0;
        detail::check(detail::record_calls(r).len(p_, &n));
        return n;
    }
    // Entry `index` of a record of kind `r` (lrb_state_variable, ...).
    Variable record_variable(std::size_t index, Record r = Record::Bearing2d) const {
        Variable v{};
        detail::check(detail::record_calls(r).variable(p_, index, &v.name, &v.unit,
                                                       &v.description, &v.offset));
        return v;
    }
    // Offset of the entry called `name` (lrb_state_offset, ...).
    std::size_t record_offset(const char *name, Record r = Record::Bearing2d) const {
        std::size_t o = 0;
        detail::check(detail::record_calls(r).offset(p_, name, &o));
        return o;
    }
    // The virgin record of kind `r` (lrb_state_init, ...), a new vector.
    std::vector<double> virgin_record(Record r = Record::Bearing2d) const {
        std::vector<double> s(record_len(r));
        detail::check(detail::record_calls(r).init(p_, s.data(), s.size()));
        return s;
    }
    // The virgin record written into a caller-owned buffer of exactly record_len(r).
    void init_record(Out state, Record r = Record::Bearing2d) const {
        detail::check(detail::record_calls(r).init(p_, state.data(), state.size()));
    }

    const lrb_params *get() const noexcept { return p_; }
    explicit operator bool() const noexcept { return p_ != nullptr; }
    // Gives up ownership (the caller frees it with lrb_params_free).
    lrb_params *release() noexcept { return std::exchange(p_, nullptr); }

  private:
    lrb_params *p_;
};

// The result of an axial-load-controlled trial (Element::set_trial_axial_load).
struct AxialTrial {
    // The solved input entry (w of a basic element, node J's vertical displacement).
    double value;
    // The report of the last trial.
    lrb_step_report report;
};

// A bearing element with its own committed and trial state (owning lrb_element).
// Move-only; the moved-from object is empty. One thread at a time per element.
class Element {
  public:
    // Takes ownership of a handle from the C API.
    explicit Element(lrb_element *e) noexcept : e_(e) {}
    Element(Element &&o) noexcept : e_(std::exchange(o.e_, nullptr)) {}
    Element &operator=(Element &&o) noexcept {
        if (this != &o) {
            lrb_element_free(e_);
            e_ = std::exchange(o.e_, nullptr);
        }
        return *this;
    }
    Element(const Element &) = delete;
    Element &operator=(const Element &) = delete;
    ~Element() { lrb_element_free(e_); }

    // A basic-level element, inputs (u, w), forces (F, P, M) (lrb_element_new).
    static Element basic(const Params &p) {
        lrb_element *e = nullptr;
        detail::check(lrb_element_new(p.get(), &e));
        return Element(e);
    }
    // A two-node 2-D element, 6 global DOF (lrb_element_new_2d).
    static Element frame2d(const Params &p, const lrb_geometry2d &g) {
        lrb_element *e = nullptr;
        detail::check(lrb_element_new_2d(p.get(), &g, &e));
        return Element(e);
    }
    // A two-node 3-D element, 12 global DOF (lrb_element_new_3d).
    static Element frame3d(const Params &p, const lrb_geometry3d &g) {
        lrb_element *e = nullptr;
        detail::check(lrb_element_new_3d(p.get(), &g, &e));
        return Element(e);
    }

    // Number of trial inputs (2, 6 or 12).
    std::size_t input_len() const noexcept { return lrb_element_input_len(e_); }
    // Number of force entries (3, 6 or 12); the tangent has input_len() * force_len().
    std::size_t force_len() const noexcept { return lrb_element_force_len(e_); }
    // Length of the element's record (lrb_element_state_len).
    std::size_t state_len() const noexcept { return lrb_element_state_len(e_); }
    // Entry `index` of the element's record (strings owned by the element).
    Variable state_variable(std::size_t index) {
        Variable v{};
        detail::check(
            lrb_element_state_variable(e_, index, &v.name, &v.unit, &v.description, &v.offset));
        return v;
    }

    // Solves a trial from the committed state (lrb_element_set_trial); returns the report
    // (dt_scale_in: the largest step growth the host accepts). On failure the thrown
    // Error carries the report, the trial and committed state are kept and commit()
    // throws LRB_ERR_TRIAL_FAILED until a successful trial or a revert.
    lrb_step_report set_trial(In input, double dt = 0.0, double dt_scale_in = 1.0) {
        lrb_step_report r = detail::report_in(dt_scale_in);
        const lrb_status s = lrb_element_set_trial(e_, input.data(), input.size(), dt, &r);
        detail::check(s, detail::written(s, r));
        return r;
    }
    // The axial-load-controlled trial (lrb_element_set_trial_axial_load): entry `dof` of
    // `input` (not read) is solved so that the axial force is `axial_force`.
    AxialTrial set_trial_axial_load(In input, std::size_t dof, double axial_force,
                                    double dt = 0.0, double dt_scale_in = 1.0) {
        AxialTrial t{0.0, detail::report_in(dt_scale_in)};
        const lrb_status s = lrb_element_set_trial_axial_load(
            e_, input.data(), input.size(), dof, axial_force, dt, &t.report, &t.value);
        detail::check(s, detail::written(s, t.report));
        return t;
    }

    // Resisting force of the current trial, into a buffer of force_len() or a new vector.
    void resisting_force(Out force) {
        detail::check(lrb_element_resisting_force(e_, force.data(), force.size()));
    }
    std::vector<double> resisting_force() {
        std::vector<double> f(force_len());
        resisting_force(f);
        return f;
    }
    // Consistent tangent of the current trial, column-major (force_len() x input_len()).
    void tangent(Out k) { detail::check(lrb_element_tangent(e_, k.data(), k.size())); }
    std::vector<double> tangent() {
        std::vector<double> k(force_len() * input_len());
        tangent(k);
        return k;
    }
    // Initial (elastic) tangent of the virgin element.
    void initial_tangent(Out k) {
        detail::check(lrb_element_initial_tangent(e_, k.data(), k.size()));
    }
    std::vector<double> initial_tangent() {
        std::vector<double> k(force_len() * input_len());
        initial_tangent(k);
        return k;
    }

    void commit() { detail::check(lrb_element_commit(e_)); }
    void revert_to_last_commit() { detail::check(lrb_element_revert_to_last_commit(e_)); }
    void revert_to_start() { detail::check(lrb_element_revert_to_start(e_)); }
    // The sticky status (lrb_element_status): LRB_OK or the code of the failed trial.
    lrb_status status() const noexcept { return lrb_element_status(e_); }

    // The committed record (checkpoint, parallel transfer), state_len() doubles.
    void committed_state(Out state) {
        detail::check(lrb_element_committed_state(e_, state.data(), state.size()));
    }
    std::vector<double> committed_state() {
        std::vector<double> s(state_len());
        committed_state(s);
        return s;
    }
    // Restarts from a committed record (lrb_element_set_committed_state); later trials are
    // bit-identical to those of an uninterrupted run. On error the element is unchanged.
    void set_committed_state(In state) {
        detail::check(lrb_element_set_committed_state(e_, state.data(), state.size()));
    }

    // The id of a named response, e.g. "P", "lateralStiffness" (lrb_response_id).
    static std::int32_t response_id(const char *name) {
        const std::int32_t id = lrb_response_id(name);
        if (id < 0) {
            throw Error(LRB_ERR_UNKNOWN_NAME, last_error_message());
        }
        return id;
    }
    // Response `id` (an LRB_RESPONSE_* constant) of the current trial.
    std::vector<double> response(std::int32_t id) {
        std::size_t n = 0, written = 0;
        detail::check(lrb_element_response_len(e_, id, &n));
        std::vector<double> v(n == 0 ? 1 : n);
        detail::check(lrb_element_response(e_, id, v.data(), v.size(), &written));
        v.resize(written);
        return v;
    }
    // Response by name (lrb_response_id, then response(id)).
    std::vector<double> response(const char *name) { return response(response_id(name)); }

    lrb_element *get() const noexcept { return e_; }
    explicit operator bool() const noexcept { return e_ != nullptr; }
    // Gives up ownership (the caller frees it with lrb_element_free).
    lrb_element *release() noexcept { return std::exchange(e_, nullptr); }

  private:
    lrb_element *e_;
};

// ---- The stateless kernels on caller-owned records (UMAT style) ----------------------
//
// Each wrapper is one C call. The records state0/state1 (or state) have the length of
// the parameter set's record (Params::record_len); the fixed-length arguments are
// checked before the call (LRB_ERR_BAD_LENGTH naming them); an empty tangent span passes
// NULL (allowed with LRB_TANGENT_NONE). The report is returned; on failure the Error
// carries it where the library wrote it.

namespace detail {
inline void same_len(const char *func, In state0, Out state1) {
    need(func, "state1", state1.size(), state0.size());
}
} // namespace detail

// lrb_integrate: the basic trial `deformation` = (u, w) from state0 into state1; force
// (F, P, M) has 3 entries, tangent 6 (column-major 3x2) or none.
inline lrb_step_report integrate(const Params &p, In state0, Out state1, In deformation,
                                 double dt, lrb_tangent_kind kind, Out force, Out tangent,
                                 double dt_scale_in = 1.0) {
    const char *f = "lrb::integrate";
    detail::same_len(f, state0, state1);
    detail::need(f, "deformation", deformation.size(), LRB_BASIC_INPUT_LEN);
    detail::need(f, "force", force.size(), LRB_BASIC_FORCE_LEN);
    double *k = detail::optional_out(f, "tangent", tangent, LRB_BASIC_TANGENT_LEN);
    lrb_step_report r = detail::report_in(dt_scale_in);
    const lrb_status s = lrb_integrate(p.get(), state0.data(), state1.data(), state0.size(),
                                       deformation.data(), dt, kind, force.data(), k, &r);
    detail::check(s, detail::written(s, r));
    return r;
}

// lrb_integrate_in_place: as integrate, on one record (committed in, trial out; untouched
// on failure).
inline lrb_step_report integrate_in_place(const Params &p, Out state, In deformation, double dt,
                                          lrb_tangent_kind kind, Out force, Out tangent,
                                          double dt_scale_in = 1.0) {
    const char *f = "lrb::integrate_in_place";
    detail::need(f, "deformation", deformation.size(), LRB_BASIC_INPUT_LEN);
    detail::need(f, "force", force.size(), LRB_BASIC_FORCE_LEN);
    double *k = detail::optional_out(f, "tangent", tangent, LRB_BASIC_TANGENT_LEN);
    lrb_step_report r = detail::report_in(dt_scale_in);
    const lrb_status s = lrb_integrate_in_place(p.get(), state.data(), state.size(),
                                                deformation.data(), dt, kind, force.data(), k, &r);
    detail::check(s, detail::written(s, r));
    return r;
}

// lrb_initial_tangent: the virgin bearing's basic tangent (3x2, column-major).
inline std::array<double, LRB_BASIC_TANGENT_LEN> initial_tangent(const Params &p) {
    std::array<double, LRB_BASIC_TANGENT_LEN> k{};
    detail::check(lrb_initial_tangent(p.get(), k.data()));
    return k;
}

// lrb_integrate_2d: the two-node 2-D trial `displacement` (6 global DOF) from state0 into
// state1 (Record::Element2d); force 6, stiffness 36 (column-major) or none.
inline lrb_step_report integrate_2d(const Params &p, const lrb_geometry2d &g, In state0,
                                    Out state1, In displacement, double dt, lrb_tangent_kind kind,
                                    Out force, Out stiffness, double dt_scale_in = 1.0) {
    const char *f = "lrb::integrate_2d";
    detail::same_len(f, state0, state1);
    detail::need(f, "displacement", displacement.size(), LRB_FRAME2D_DOF);
    detail::need(f, "force", force.size(), LRB_FRAME2D_DOF);
    double *k = detail::optional_out(f, "stiffness", stiffness, LRB_FRAME2D_TANGENT_LEN);
    lrb_step_report r = detail::report_in(dt_scale_in);
    const lrb_status s =
        lrb_integrate_2d(p.get(), &g, state0.data(), state1.data(), state0.size(),
                         displacement.data(), dt, kind, force.data(), k, &r);
    detail::check(s, detail::written(s, r));
    return r;
}

// lrb_integrate_2d_in_place.
inline lrb_step_report integrate_2d_in_place(const Params &p, const lrb_geometry2d &g, Out state,
                                             In displacement, double dt, lrb_tangent_kind kind,
                                             Out force, Out stiffness, double dt_scale_in = 1.0) {
    const char *f = "lrb::integrate_2d_in_place";
    detail::need(f, "displacement", displacement.size(), LRB_FRAME2D_DOF);
    detail::need(f, "force", force.size(), LRB_FRAME2D_DOF);
    double *k = detail::optional_out(f, "stiffness", stiffness, LRB_FRAME2D_TANGENT_LEN);
    lrb_step_report r = detail::report_in(dt_scale_in);
    const lrb_status s = lrb_integrate_2d_in_place(p.get(), &g, state.data(), state.size(),
                                                   displacement.data(), dt, kind, force.data(),
                                                   k, &r);
    detail::check(s, detail::written(s, r));
    return r;
}

// lrb_initial_tangent_2d: the virgin element's 6x6 global stiffness.
inline std::array<double, LRB_FRAME2D_TANGENT_LEN> initial_tangent_2d(const Params &p,
                                                                      const lrb_geometry2d &g) {
    std::array<double, LRB_FRAME2D_TANGENT_LEN> k{};
    detail::check(lrb_initial_tangent_2d(p.get(), &g, k.data()));
    return k;
}

// lrb_integrate_3d: the two-node 3-D trial `displacement` (12 global DOF) from state0 into
// state1 (Record::Element3d); force 12, stiffness 144 (column-major) or none.
inline lrb_step_report integrate_3d(const Params &p, const lrb_geometry3d &g, In state0,
                                    Out state1, In displacement, double dt, lrb_tangent_kind kind,
                                    Out force, Out stiffness, double dt_scale_in = 1.0) {
    const char *f = "lrb::integrate_3d";
    detail::same_len(f, state0, state1);
    detail::need(f, "displacement", displacement.size(), LRB_FRAME3D_DOF);
    detail::need(f, "force", force.size(), LRB_FRAME3D_DOF);
    double *k = detail::optional_out(f, "stiffness", stiffness, LRB_FRAME3D_TANGENT_LEN);
    lrb_step_report r = detail::report_in(dt_scale_in);
    const lrb_status s =
        lrb_integrate_3d(p.get(), &g, state0.data(), state1.data(), state0.size(),
                         displacement.data(), dt, kind, force.data(), k, &r);
    detail::check(s, detail::written(s, r));
    return r;
}

// lrb_integrate_3d_in_place.
inline lrb_step_report integrate_3d_in_place(const Params &p, const lrb_geometry3d &g, Out state,
                                             In displacement, double dt, lrb_tangent_kind kind,
                                             Out force, Out stiffness, double dt_scale_in = 1.0) {
    const char *f = "lrb::integrate_3d_in_place";
    detail::need(f, "displacement", displacement.size(), LRB_FRAME3D_DOF);
    detail::need(f, "force", force.size(), LRB_FRAME3D_DOF);
    double *k = detail::optional_out(f, "stiffness", stiffness, LRB_FRAME3D_TANGENT_LEN);
    lrb_step_report r = detail::report_in(dt_scale_in);
    const lrb_status s = lrb_integrate_3d_in_place(p.get(), &g, state.data(), state.size(),
                                                   displacement.data(), dt, kind, force.data(),
                                                   k, &r);
    detail::check(s, detail::written(s, r));
    return r;
}

// lrb_initial_tangent_3d: the virgin element's 12x12 global stiffness.
inline std::array<double, LRB_FRAME3D_TANGENT_LEN> initial_tangent_3d(const Params &p,
                                                                      const lrb_geometry3d &g) {
    std::array<double, LRB_FRAME3D_TANGENT_LEN> k{};
    detail::check(lrb_initial_tangent_3d(p.get(), &g, k.data()));
    return k;
}

// The library's version string and ABI check: true when the loaded library's ABI is the
// one this header was compiled with.
inline const char *version() noexcept { return lrb_version(); }
inline bool abi_matches() noexcept { return lrb_abi_version() == LRB_ABI_VERSION; }

} // namespace lrb

#endif // LRB_HPP
