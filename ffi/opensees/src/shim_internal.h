/*
 * shim_internal.h -- what the translation units of the shim share (not installed, not part
 * of any public interface).
 *
 * The shim is the lead-rubber bearing element as an OpenSees Element inside openseespy: a
 * small C++ subclass of OpenSees's Element (declared in our own ops_min_abi.h, never from
 * OpenSees headers) whose every virtual forwards to the Rust element behind the C ABI of
 * liblrb (include/lrb.h). Loaded by the Python package lead_rubber_opensees with ctypes
 * after `import openseespy.opensees`, it adds elements to the interpreter's own domain
 * (ops_getdomain_), after which OpenSees treats them like built-in elements.
 *
 * Because the shim is bound to one binary layout of the host, nothing may run before the
 * runtime ABI guard (lrbos_abi_check) has compared that layout with the loaded host and
 * passed: lrbos_add_element refuses otherwise. See docs/opensees.md.
 *
 * Files (all compiled into liblrb_opensees.so by build_backend/lrbos_backend.py):
 *   common.cpp       string helpers, host-library look-ups, output to host streams
 *   element.cpp      LeadRubberElement: state determination, matrices, responses, Print
 *   abi_guard.cpp    the runtime ABI guard: vtable slots, data layout, stream slot
 *   add_element.cpp  an lrbos_element_spec -> a LeadRubberElement in the domain
 *   element_args.cpp the element's command syntax (Tcl's `element LeadRubber ...`)
 *   api.cpp          the exported lrbos_* functions (called from Python through ctypes)
 * and, for Tcl OpenSees only (LeadRubber.so, built by the same backend):
 *   tcl_package.cpp  OPS_LeadRubber, which Tcl OpenSees's package loader calls
 *
 * Units: the element works in kN, mm, s (the model must use them too).
 */
#ifndef LRBOS_SHIM_INTERNAL_H
#define LRBOS_SHIM_INTERNAL_H

#include "ops_min_abi.h"

#include "lrb.h"

#include <cstddef>
#include <set>
#include <string>
#include <vector>

/* An exported function of the C API: its declaration and its definition. */
#define LRBOS_EXPORT_DECL __attribute__((visibility("default")))
#define LRBOS_EXPORT extern "C" LRBOS_EXPORT_DECL

/* ------------------------------------------------ lrbos_add_element's input -- */

/* Everything needed to make one element (filled by the Python loader; mirrored by
   lead_rubber_opensees._loader._Spec, field for field). */
typedef struct lrbos_element_spec {
    int ndm;               /* 2 (ndf 3), 3 (ndf 6) or 0: from node I's coordinates */
    int tag, node_i, node_j;
    int params_kind;       /* 0 preset name, 1 TOML text, 2 JSON text, 3 flat values */
    const char *text;      /* preset name, TOML or JSON text */
    size_t text_len;
    const double *values;  /* flat values (lrb_params_from_values) */
    size_t n_values;
    int has_orient_x;      /* local x given (required for coincident nodes) */
    double orient_x[3];
    int has_orient_y;      /* 3-D: vector in the local x-y plane */
    double orient_y[3];
    double shear_dist;     /* sD in [0, 1] */
    double rot_stiffness;  /* < 0: the parameters' k_theta */
    double tor_stiffness;  /* < 0: G0 J / Tr (3-D) */
    double mass;           /* total, lumped half on each node's translations */
    int do_rayleigh;       /* Rayleigh damping of the domain applies to the element */
    const char *units;     /* the host model's unit system ("kN-mm-s", "N-m-s", "kip-in-s",
                              or an explicit FORCE-LENGTH-s such as "N-mm-s"):
                              the parameters are converted into it; NULL or "": the
                              parameters' own units */
} lrbos_element_spec;

/* Error categories of lrbos_add_element (the Python loader maps them to exceptions). */
#define LRBOS_ERR_GUARD 1   /* the ABI guard has not passed */
#define LRBOS_ERR_MODEL 2   /* nodes, DOFs, tag */
#define LRBOS_ERR_PARAMS 3  /* bearing parameters */
#define LRBOS_ERR_GEOMETRY 4 /* geometry (orientation, shear distance, springs) */
#define LRBOS_ERR_HOST 5    /* the domain refused the element */

/* The exported C API (api.cpp; documented there, bound by lead_rubber_opensees._loader). */
extern "C" {
LRBOS_EXPORT_DECL int lrbos_layout(void);
LRBOS_EXPORT_DECL const char *lrbos_host_path(void);
LRBOS_EXPORT_DECL int lrbos_abi_check(int verbose, int shift, char *report, size_t report_len);
LRBOS_EXPORT_DECL int lrbos_add_element(const lrbos_element_spec *s, char *err, size_t err_len);
LRBOS_EXPORT_DECL int lrbos_add_element_args(int argc, const char *const *argv, char *err,
                                             size_t err_len);
LRBOS_EXPORT_DECL size_t lrbos_element_last_error(int tag, char *buf, size_t len);
LRBOS_EXPORT_DECL int lrbos_is_lead_rubber_element(int tag);
LRBOS_EXPORT_DECL int lrbos_live_elements(void);
LRBOS_EXPORT_DECL long long lrbos_state_determinations(void);
LRBOS_EXPORT_DECL void lrbos_reset_state_determinations(void);
LRBOS_EXPORT_DECL void lrbos_set_timing(int on);
LRBOS_EXPORT_DECL double lrbos_element_seconds(void);
LRBOS_EXPORT_DECL void lrbos_set_warnings(int on);
}

namespace lrbos {

/* ---------------------------------------------------------------- globals -- */

/* Set by a passing guard run with shift 0 (abi_guard.cpp); elements can only be made
   after it. */
extern bool g_guard_passed;
/* Slot of OPS_Stream::operator<<(const char *) in the host's OPS_Stream vtable
   (discovered by the guard; -1 = unknown, Print then writes nothing). common.cpp. */
extern int g_stream_cstr_slot;
/* Slots of the Channel methods sendSelf/recvSelf call, sendID and recvID (discovered by
   the guard in the vtables of the concrete channels; -1 = unknown), and the typeinfo of
   those channel classes (a channel of any other class is refused). common.cpp. */
const int kChannelMethods = 2;
const int kChannelClasses = 4;
enum ChannelMethod { kSendID = 0, kRecvID = 1 };
extern int g_channel_slots[kChannelMethods];
extern const void *g_channel_typeinfo[kChannelClasses];
/* Print a warning on stderr when a state determination fails. element.cpp. */
extern int g_warnings;
/* Number of element state determinations (update() calls) since the last reset. */
extern long long g_state_determinations;
/* Time spent in liblrb by update, getTangentStiff and getResistingForce (ns), measured
   only while g_timing is on (for the cost comparison, docs/opensees.md). element.cpp. */
extern int g_timing;
extern long long g_element_ns;

/* Bytes allocated for a host ElementResponse (the host's object is 80; the guard checks
   that it stays within this allocation). */
const size_t kResponseAlloc = 256;

/* ------------------------------------------------------------ common.cpp -- */

std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* liblrb's last error message on this thread. */
std::string lrb_message();
/* Copies `s` into `buf` (NUL-terminated, truncated to `len - 1`); NULL or 0 is a no-op. */
void copy_out(const std::string &s, char *buf, size_t len);

/* The handle of the loaded host library (the object that defines ops_getdomain_), or
   NULL; and a symbol of it. */
void *host_handle();
void *host_sym(const char *name);
/* Path of the host library ("" if unknown). */
const std::string &host_path();
/* The typeinfo object a polymorphic object's vtable points at. */
const void *typeinfo_of(const void *object);
/* Writes `text` to a host stream through the discovered operator<<(const char *) slot, so
   that the stream's own override (StandardStream, DataFileStream, ...) runs; nothing
   before the guard has found the slot. */
void stream_puts(OPS_Stream &s, const char *text);
/* Channel::sendID / recvID through the discovered slots of the channel's own vtable: 0 or
   the channel's negative result; -1 (and `why`) when the guard found no slots or the
   channel is not of a class whose slots it checked. */
int channel_send_id(Channel &c, int dbTag, int commitTag, const ID &v, std::string *why);
int channel_recv_id(Channel &c, int dbTag, int commitTag, ID &v, std::string *why);

/* ----------------------------------------------------------- element.cpp -- */

/* What Print shows of the bearing. liblrb has no getter for an element's parameters, so
   add_element captures them from the parameter handle the element was made from. */
struct BearingDescription {
    bool known;                          /* the two calls below succeeded */
    double values[LRB_PARAM_VALUES_LEN]; /* lrb_params_to_values */
    lrb_bearing_info info;               /* lrb_params_info */
    double shear_dist;                   /* the geometry as given */
    double rot_stiffness;                /* < 0: the parameters' k_theta */
    double tor_stiffness;                /* < 0: G0 J / Tr (3-D only) */
    const char *units;                   /* lrb_params_units: the element's unit system */
};

/* The lead-rubber bearing element: every virtual forwards to the liblrb element handle. */
class LeadRubberElement : public Element {
  public:
    /* Takes ownership of `lrb`. */
    LeadRubberElement(int tag, int ndm, int nodeI, int nodeJ, lrb_element *lrb, double mass,
                      bool doRayleigh, const BearingDescription &bearing);
    ~LeadRubberElement() override;

    /* identity and topology */
    const char *getClassType() const override;
    int getNumExternalNodes() const override;
    const ID &getExternalNodes() override;
    Node **getNodePtrs() override;
    int getNumDOF() override;
    void setDomain(Domain *domain) override;

    /* state */
    int update() override;
    int commitState() override;
    int revertToLastCommit() override;
    int revertToStart() override;

    /* stiffness, mass, damping, forces */
    const Matrix &getTangentStiff() override;
    const Matrix &getInitialStiff() override;
    const Matrix &getMass() override;
    const Matrix &getDamp() override;
    const Vector &getResistingForce() override;
    const Vector &getResistingForceIncInertia() override;
    void zeroLoad() override;
    int addLoad(ElementalLoad *load, double factor) override;
    int addInertiaLoadToUnbalance(const Vector &accel) override;

    /* responses */
    Response *setResponse(const char **argv, int argc, OPS_Stream &output) override;
    int getResponse(int id, Information &info) override;

    /* the rest of the interface */
    void Print(OPS_Stream &s, int flag) override;
    int displaySelf(Renderer &r, int mode, float fact, const char **modes, int num) override;
    int sendSelf(int commitTag, Channel &channel) override;
    int recvSelf(int commitTag, Channel &channel, FEM_ObjectBroker &broker) override;
#ifdef LRBOS_TEST_EXTRA_VIRTUAL
    int lrbosTestExtraSlot() override;
#endif

    const std::string &lastError() const { return lastError_; }
    lrb_element *handle() const { return lrb_; }

  private:
    void fail(const std::string &msg);
    std::string printText();
    std::string printJson();
    /* The domain's current (pseudo-)time, 0 without a domain. */
    double domainTime() const;
    /* The ID sendSelf sends (element.cpp), or false with the reason. */
    bool sendMessage(std::vector<int> *out, std::string *why) const;


    lrb_element *lrb_; /* first member: 8-aligned, right after the host's 104 bytes */
    int ndm_, ndf_, ndof_;
    double mass_;
    bool doRayleigh_;
    ID connected_;
    Node *theNodes_[2];
    Matrix *K_, *K0_, *M_, *C0_;
    Vector *R_, *RI_, *load_;
    std::vector<double> out_; /* responses; sized by setResponse (records are long) */
    std::string lastError_;
    BearingDescription bearing_;
    /* The domain time of the last commit (of setDomain, 0 after revertToStart): the
       reference of the step's time increment dt that update() passes to liblrb. */
    double committedTime_;
    /* After recvSelf: the force and tangent sent with the restored state (heldR_, heldK_,
       valid while heldValid_: until the next commit), shown instead of the handle's
       re-solved ones while held_ (until the next update that moves the element away
       from the restored nodal displacements heldU_). element.cpp, sendMessage. */
    bool held_, heldValid_;
    std::vector<double> heldR_, heldK_, heldU_;
    void holdRestored();
};

/* Every element made by this library, alive (the destructor removes it). */
extern std::set<LeadRubberElement *> g_live;
/* The live element of ours with `tag`, or NULL. */
LeadRubberElement *find_element(int tag);

/* --------------------------------------------------------- abi_guard.cpp -- */

/* Runs the ABI guard (see lrbos_abi_check in api.cpp) and writes its report into
   `report`; returns the number of mismatches. Sets g_guard_passed and
   g_stream_cstr_slot. */
int run_abi_guard(bool verbose, int shift, std::string *report);

/* ------------------------------------------------------- add_element.cpp -- */

/* Makes the element `spec` describes and adds it to the interpreter's domain. Returns 0,
   or one of the LRBOS_ERR_* codes with the message in `err`. */
int add_element(const lrbos_element_spec *spec, std::string *err);
/* The same without adding it: the new element (owned by the caller) in `*out`. The Tcl
   package hands it to the Tcl interpreter, which adds it. */
int make_element(const lrbos_element_spec *spec, LeadRubberElement **out, std::string *err);

/* ------------------------------------------------------ element_args.cpp -- */

/* A parsed command line: the spec and the storage its pointers point into. */
struct ParsedElement {
    ParsedElement() : spec() {}
    lrbos_element_spec spec;
    std::string text;           /* preset name or parameter-file contents */
    std::vector<double> values; /* flat values */
    std::string units;          /* -units NAME */
};
/* Parses `argv` ($tag $iNode $jNode <parameters> <options>, element_args.cpp documents
   the syntax) into `out`. Returns 0, or an LRBOS_ERR_* code with the message in `err`. */
int parse_element_args(int argc, const char *const *argv, ParsedElement *out,
                       std::string *err);

} // namespace lrbos

#endif /* LRBOS_SHIM_INTERNAL_H */
