/*
 * shim.cpp -- the lead-rubber bearing element as an OpenSees Element inside openseespy.
 *
 * A small C++ subclass of OpenSees's Element (declared in our own ops_min_abi.h, never from
 * OpenSees headers) whose every virtual forwards to the Rust element behind the C ABI of
 * liblrb (include/lrb.h). Loaded by the Python package lead_rubber_opensees with ctypes
 * after `import openseespy.opensees`, it adds elements to the interpreter's own domain
 * (ops_getdomain_), after which OpenSees treats them like built-in elements.
 *
 * Because the shim is bound to one binary layout of the host, nothing may run before the
 * runtime ABI guard lrbos_abi_check() has compared that layout with the loaded host and
 * passed: lrbos_add_element refuses otherwise. See docs/opensees.md.
 *
 * Units: the element works in kN, mm, s (the model must use them too).
 * Build: g++ -std=c++11 -O2 -fPIC -shared (ffi/opensees/build_backend.py does it).
 */
#include "ops_min_abi.h"

#include "lrb.h"

#include <dlfcn.h>
#include <link.h>

#include <time.h>

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <set>
#include <string>

#define LRBOS_EXPORT extern "C" __attribute__((visibility("default")))

static_assert(sizeof(Vector) == 24, "Vector layout");
static_assert(sizeof(Matrix) == 32, "Matrix layout");
static_assert(sizeof(ID) == 24, "ID layout");
static_assert(sizeof(Element) == LRBOS_HOST_SIZEOF_ELEMENT, "Element layout");
static_assert(sizeof(ElementResponse) == LRBOS_HOST_SIZEOF_ELEMENT_RESPONSE,
              "ElementResponse layout");

namespace {

/* ------------------------------------------------------------------ globals -- */

/* Set by a passing lrbos_abi_check(0, ...); elements can only be made after it. */
bool g_guard_passed = false;
/* Slot of OPS_Stream::operator<<(const char *) in the host's OPS_Stream vtable
   (discovered by the guard; -1 = unknown, Print then writes nothing). */
int g_stream_cstr_slot = -1;
/* Print a warning on stderr when a state determination fails. */
int g_warnings = 1;
/* Number of element state determinations (update() calls) since the last reset. */
long long g_state_determinations = 0;
/* Time spent in liblrb by update, getTangentStiff and getResistingForce (ns), measured
   only while g_timing is on (for the cost comparison, docs/opensees.md). */
int g_timing = 0;
long long g_element_ns = 0;

long long now_ns() {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long long)t.tv_sec * 1000000000LL + t.tv_nsec;
}

/* Adds the time of its scope to g_element_ns when timing is on. */
struct ScopeTimer {
    long long t0;
    ScopeTimer() : t0(g_timing ? now_ns() : 0) {}
    ~ScopeTimer() {
        if (g_timing) {
            g_element_ns += now_ns() - t0;
        }
    }
};

const int kClassTag = 0x4c5242; /* "LRB": no OpenSees class tag is this large */
const size_t kResponseAlloc = 256; /* bytes allocated for a host ElementResponse */

std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char *fmt, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return buf;
}

std::string lrb_message() {
    char buf[2048];
    lrb_last_error_message(buf, sizeof buf);
    return buf;
}

void copy_out(const std::string &s, char *buf, size_t len) {
    if (buf == NULL || len == 0) {
        return;
    }
    size_t n = s.size() < len - 1 ? s.size() : len - 1;
    memcpy(buf, s.data(), n);
    buf[n] = 0;
}

/* --------------------------------------------------------- host look-ups -- */

/* The handle of the loaded host library (the object that defines ops_getdomain_). */
void *host_handle() {
    static void *h = NULL;
    if (h == NULL) {
        Dl_info info;
        if (dladdr(reinterpret_cast<void *>(&ops_getdomain_), &info) != 0 &&
            info.dli_fname != NULL) {
            h = dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD);
        }
    }
    return h;
}

void *host_sym(const char *name) {
    void *h = host_handle();
    return h == NULL ? NULL : dlsym(h, name);
}

/* The typeinfo object a polymorphic object's vtable points at. */
const void *typeinfo_of(const void *object) {
    void *const *vptr = *reinterpret_cast<void *const *const *>(object);
    return vptr[-1];
}

/* Writes `text` to a host stream through the discovered operator<<(const char *) slot, so
   that the stream's own override (StandardStream, DataFileStream, ...) runs. */
void stream_puts(OPS_Stream &s, const char *text) {
    if (g_stream_cstr_slot < 0) {
        return;
    }
    typedef OPS_Stream &(*put_fn)(OPS_Stream *, const char *);
    void *const *vptr = *reinterpret_cast<void *const *const *>(&s);
    reinterpret_cast<put_fn>(vptr[g_stream_cstr_slot])(&s, text);
}

/* ------------------------------------------------------------- the element -- */

class LeadRubberElement;
std::set<LeadRubberElement *> g_live; /* every element made by this library, alive */

class LeadRubberElement : public Element {
  public:
    /* Takes ownership of `lrb`. */
    LeadRubberElement(int tag, int ndm, int nodeI, int nodeJ, lrb_element *lrb, double mass,
                      bool doRayleigh)
        : Element(tag, kClassTag), lrb_(lrb), ndm_(ndm), ndf_(ndm == 2 ? 3 : 6),
          ndof_(2 * (ndm == 2 ? 3 : 6)), mass_(mass), doRayleigh_(doRayleigh),
          connected_(2), K_(NULL), K0_(NULL), M_(NULL), C0_(NULL), R_(NULL), RI_(NULL),
          load_(NULL) {
        theNodes_[0] = theNodes_[1] = NULL;
        connected_.data[0] = nodeI;
        connected_.data[1] = nodeJ;
        K_ = new Matrix(ndof_, ndof_);
        K0_ = new Matrix(ndof_, ndof_);
        M_ = new Matrix(ndof_, ndof_);
        C0_ = new Matrix(ndof_, ndof_);
        R_ = new Vector(ndof_);
        RI_ = new Vector(ndof_);
        load_ = new Vector(ndof_);
        /* Lumped mass: half on each node's translational DOFs (as the built-in bearings). */
        for (int node = 0; node < 2; node++) {
            for (int i = 0; i < ndm_; i++) {
                int k = node * ndf_ + i;
                M_->data[k + ndof_ * k] = 0.5 * mass_;
            }
        }
        lrb_element_initial_tangent(lrb_, K0_->data, (size_t)(ndof_ * ndof_));
        lrb_element_tangent(lrb_, K_->data, (size_t)(ndof_ * ndof_));
        lrb_element_resisting_force(lrb_, R_->theData, (size_t)ndof_);
        g_live.insert(this);
    }

    ~LeadRubberElement() {
        g_live.erase(this);
        lrb_element_free(lrb_);
        delete K_;
        delete K0_;
        delete M_;
        delete C0_;
        delete R_;
        delete RI_;
        delete load_;
    }

    /* ---- identity and topology ---- */
    const char *getClassType() const {
        return ndm_ == 2 ? "LeadRubberMechanistic2d" : "LeadRubberMechanistic3d";
    }
    int getNumExternalNodes() const { return 2; }
    const ID &getExternalNodes() { return connected_; }
    Node **getNodePtrs() { return theNodes_; }
    int getNumDOF() { return ndof_; }

    void setDomain(Domain *domain) {
        theNodes_[0] = theNodes_[1] = NULL;
        if (domain != NULL) {
            for (int i = 0; i < 2; i++) {
                Node *n = domain->getNode(connected_.data[i]);
                if (n == NULL || typeinfo_of(n) != host_sym("_ZTI4Node") ||
                    n->getNumberDOF() != ndf_) {
                    fail(format("setDomain: node %d is missing, not a plain Node or has the "
                                "wrong number of DOFs",
                                connected_.data[i]));
                    return;
                }
                theNodes_[i] = n;
            }
        }
        this->DomainComponent::setDomain(domain);
    }

    /* ---- state ---- */
    int update() {
        if (theNodes_[0] == NULL || theNodes_[1] == NULL) {
            return -1;
        }
        const Vector &d1 = theNodes_[0]->getTrialDisp();
        const Vector &d2 = theNodes_[1]->getTrialDisp();
        if (d1.sz != ndf_ || d2.sz != ndf_) {
            return -1;
        }
        double ug[12];
        for (int i = 0; i < ndf_; i++) {
            ug[i] = d1.theData[i];
            ug[ndf_ + i] = d2.theData[i];
        }
        g_state_determinations++;
        lrb_status rc;
        {
            ScopeTimer timer;
            rc = lrb_element_set_trial(lrb_, ug, (size_t)ndof_, 0.0, NULL);
        }
        if (rc != LRB_OK) {
            /* The handle keeps the previous trial and the committed state; OpenSees sees
               a failed update and cuts or reverts the step. */
            fail(format("update: %s", lrb_message().c_str()));
            return -1;
        }
        return 0;
    }

    int commitState() {
        lrb_status rc = lrb_element_commit(lrb_);
        if (rc != LRB_OK) {
            fail(format("commitState: %s", lrb_message().c_str()));
            return -1;
        }
        /* The host's part: keeps the committed stiffness for Rayleigh beta_Kc. */
        return this->Element::commitState();
    }

    int revertToLastCommit() {
        return lrb_element_revert_to_last_commit(lrb_) == LRB_OK ? 0 : -1;
    }

    int revertToStart() {
        if (lrb_element_revert_to_start(lrb_) != LRB_OK) {
            return -1;
        }
        return this->Element::revertToStart();
    }

    /* ---- stiffness, mass, damping, forces ---- */
    const Matrix &getTangentStiff() {
        ScopeTimer timer;
        lrb_element_tangent(lrb_, K_->data, (size_t)(ndof_ * ndof_));
        return *K_;
    }
    const Matrix &getInitialStiff() { return *K0_; }
    const Matrix &getMass() { return *M_; }
    const Matrix &getDamp() {
        /* Rayleigh damping only when asked for (-doRayleigh of the built-in bearings). */
        if (doRayleigh_) {
            return this->Element::getDamp();
        }
        return *C0_;
    }

    const Vector &getResistingForce() {
        ScopeTimer timer;
        lrb_element_resisting_force(lrb_, R_->theData, (size_t)ndof_);
        return *R_;
    }

    const Vector &getResistingForceIncInertia() {
        const Vector &r = getResistingForce();
        for (int i = 0; i < ndof_; i++) {
            RI_->theData[i] = r.theData[i] - load_->theData[i];
        }
        if (doRayleigh_ && (alphaM != 0.0 || betaK != 0.0 || betaK0 != 0.0 || betaKc != 0.0)) {
            const Vector &c = this->getRayleighDampingForces();
            for (int i = 0; i < ndof_ && i < c.sz; i++) {
                RI_->theData[i] += c.theData[i];
            }
        }
        if (mass_ != 0.0 && theNodes_[0] != NULL && theNodes_[1] != NULL) {
            for (int node = 0; node < 2; node++) {
                const Vector &a = theNodes_[node]->getTrialAccel();
                for (int i = 0; i < ndm_ && i < a.sz; i++) {
                    RI_->theData[node * ndf_ + i] += 0.5 * mass_ * a.theData[i];
                }
            }
        }
        return *RI_;
    }

    void zeroLoad() {
        for (int i = 0; i < ndof_; i++) {
            load_->theData[i] = 0.0;
        }
    }

    int addLoad(ElementalLoad *, double) {
        fail("addLoad: element loads are not supported (apply nodal loads)");
        return -1;
    }

    int addInertiaLoadToUnbalance(const Vector &accel) {
        if (mass_ == 0.0 || theNodes_[0] == NULL || theNodes_[1] == NULL) {
            return 0;
        }
        for (int node = 0; node < 2; node++) {
            const Vector &ra = theNodes_[node]->getRV(accel);
            if (ra.sz != ndf_) {
                fail("addInertiaLoadToUnbalance: the ground-motion vector does not match the "
                     "nodes' DOFs");
                return -1;
            }
            for (int i = 0; i < ndm_; i++) {
                load_->theData[node * ndf_ + i] -= 0.5 * mass_ * ra.theData[i];
            }
        }
        return 0;
    }

    /* ---- responses ---- */
    Response *setResponse(const char **argv, int argc, OPS_Stream &) {
        if (argc < 1 || argv == NULL || argv[0] == NULL) {
            return NULL;
        }
        int id = lrb_response_id(argv[0]);
        size_t n = 0;
        if (id < 0 || lrb_element_response_len(lrb_, id, &n) != LRB_OK || n == 0) {
            return NULL;
        }
        Vector shape((int)n);
        void *mem = ::operator new(kResponseAlloc);
        memset(mem, 0, kResponseAlloc);
        ElementResponse *r = new (mem) ElementResponse(this, id, shape);
        return reinterpret_cast<Response *>(r);
    }

    int getResponse(int id, Information &info) {
        size_t written = 0;
        if (lrb_element_response(lrb_, id, out_, sizeof out_ / sizeof out_[0], &written) !=
            LRB_OK) {
            fail(format("getResponse: %s", lrb_message().c_str()));
            return -1;
        }
        Vector v(out_, (int)written);
        return info.setVector(v);
    }

    /* ---- the rest of the interface ---- */
    void Print(OPS_Stream &s, int) {
        double f[12];
        std::string text = format("Element: %d type: %s iNode: %d jNode: %d mass: %g "
                                  "doRayleigh: %d\n",
                                  this->theTag, getClassType(), connected_.data[0],
                                  connected_.data[1], mass_, doRayleigh_ ? 1 : 0);
        if (lrb_element_resisting_force(lrb_, f, (size_t)ndof_) == LRB_OK) {
            text += "  resisting force:";
            for (int i = 0; i < ndof_; i++) {
                text += format(" %.6g", f[i]);
            }
            text += "\n";
        }
        stream_puts(s, text.c_str());
    }
    int displaySelf(Renderer &, int, float, const char **, int) { return 0; }
    int sendSelf(int, Channel &) {
        fail("sendSelf: not supported (no parallel or database use)");
        return -1;
    }
    int recvSelf(int, Channel &, FEM_ObjectBroker &) {
        fail("recvSelf: not supported (no parallel or database use)");
        return -1;
    }
#ifdef LRBOS_TEST_EXTRA_VIRTUAL
    int lrbosTestExtraSlot() { return 0; }
#endif

    const std::string &lastError() const { return lastError_; }
    lrb_element *handle() const { return lrb_; }

  private:
    void fail(const std::string &msg) {
        lastError_ = msg;
        if (g_warnings) {
            fprintf(stderr, "WARNING lead_rubber_element %d: %s\n", this->theTag, msg.c_str());
        }
    }

    lrb_element *lrb_; /* first member: 8-aligned, right after the host's 104 bytes */
    int ndm_, ndf_, ndof_;
    double mass_;
    bool doRayleigh_;
    ID connected_;
    Node *theNodes_[2];
    Matrix *K_, *K0_, *M_, *C0_;
    Vector *R_, *RI_, *load_;
    double out_[LRB_FRAME3D_TANGENT_LEN];
    std::string lastError_;
};

LeadRubberElement *find_element(int tag) {
    for (std::set<LeadRubberElement *>::iterator it = g_live.begin(); it != g_live.end();
         ++it) {
        if ((*it)->theTag == tag) {
            return *it;
        }
    }
    return NULL;
}

/* ================================================================ ABI guard == */

/* The slot the compiler assigned to a virtual member function of OUR declarations: under
   the Itanium C++ ABI a pointer to a virtual member stores 1 + the byte offset of its entry
   in the vtable (an even function address otherwise). */
template <typename PMF> long slot_of(PMF pmf) {
    struct Rep {
        uintptr_t ptr;
        ptrdiff_t adj;
    } rep;
    static_assert(sizeof(PMF) == sizeof(Rep), "Itanium pointer-to-member layout");
    memcpy(&rep, &pmf, sizeof rep);
    if ((rep.ptr & 1) == 0) {
        return -1;
    }
    return (long)((rep.ptr - 1) / sizeof(void *));
}

struct SlotSpec {
    const char *what;  /* readable name */
    long ours;         /* slot in our declaration */
    const char *base;  /* mangled name of the implementation in the host's Element (or
                          MovableObject) vtable; NULL = pure virtual there */
    const char *konst; /* "K" for a const member function, "" otherwise */
    const char *tail;  /* <name-length><name>E<parameters> of the mangled name */
};

#define EL(ret, name, params, cv, base, konst, tail)                                      \
    {#name, slot_of(static_cast<ret (Element::*) params cv>(&Element::name)), base, konst, \
     tail}

/* Our Element slots, each with what the host must have there. */
void element_slots(SlotSpec *s, int *n) {
    const SlotSpec t[] = {
        {"Print", slot_of(static_cast<void (TaggedObject::*)(OPS_Stream &, int)>(
                      &TaggedObject::Print)),
         NULL, "", "5PrintER10OPS_Streami"},
        {"setDomain", slot_of(static_cast<void (DomainComponent::*)(Domain *)>(
                          &DomainComponent::setDomain)),
         "_ZN15DomainComponent9setDomainEP6Domain", "", "9setDomainEP6Domain"},
        {"getDomain", slot_of(static_cast<Domain *(DomainComponent::*)() const>(
                          &DomainComponent::getDomain)),
         "_ZNK15DomainComponent9getDomainEv", "K", "9getDomainEv"},
        EL(int, displaySelf, (Renderer &, int, float, const char **, int), ,
           "_ZN7Element11displaySelfER8RendererifPPKci", "", "11displaySelfER8RendererifPPKci"),
        EL(int, getNumExternalNodes, (), const, NULL, "K", "19getNumExternalNodesEv"),
        EL(const ID &, getExternalNodes, (), , NULL, "", "16getExternalNodesEv"),
        EL(Node **, getNodePtrs, (), , NULL, "", "11getNodePtrsEv"),
        EL(int, getNumDOF, (), , NULL, "", "9getNumDOFEv"),
        EL(double, getCharacteristicLength, (), , "_ZN7Element23getCharacteristicLengthEv", "",
           "23getCharacteristicLengthEv"),
        EL(int, commitState, (), , "_ZN7Element11commitStateEv", "", "11commitStateEv"),
        EL(int, revertToLastCommit, (), , NULL, "", "18revertToLastCommitEv"),
        EL(int, revertToStart, (), , "_ZN7Element13revertToStartEv", "", "13revertToStartEv"),
        EL(int, update, (), , "_ZN7Element6updateEv", "", "6updateEv"),
        EL(bool, isSubdomain, (), , "_ZN7Element11isSubdomainEv", "", "11isSubdomainEv"),
        EL(const Matrix &, getTangentStiff, (), , NULL, "", "15getTangentStiffEv"),
        EL(const Matrix &, getInitialStiff, (), , NULL, "", "15getInitialStiffEv"),
        EL(const Matrix &, getDamp, (), , "_ZN7Element7getDampEv", "", "7getDampEv"),
        EL(const Matrix &, getMass, (), , "_ZN7Element7getMassEv", "", "7getMassEv"),
        EL(const Matrix &, getGeometricTangentStiff, (), ,
           "_ZN7Element24getGeometricTangentStiffEv", "", "24getGeometricTangentStiffEv"),
        EL(void, zeroLoad, (), , "_ZN7Element8zeroLoadEv", "", "8zeroLoadEv"),
        EL(int, addLoad, (ElementalLoad *, double), , "_ZN7Element7addLoadEP13ElementalLoadd",
           "", "7addLoadEP13ElementalLoadd"),
        EL(int, addLoad, (ElementalLoad *, const Vector &), ,
           "_ZN7Element7addLoadEP13ElementalLoadRK6Vector", "", "7addLoadEP13ElementalLoadRK6Vector"),
        EL(int, addInertiaLoadToUnbalance, (const Vector &), ,
           "_ZN7Element25addInertiaLoadToUnbalanceERK6Vector", "",
           "25addInertiaLoadToUnbalanceERK6Vector"),
        EL(int, setRayleighDampingFactors, (double, double, double, double), ,
           "_ZN7Element25setRayleighDampingFactorsEdddd", "", "25setRayleighDampingFactorsEdddd"),
        EL(int, setDamping, (Domain *, Damping *), , "_ZN7Element10setDampingEP6DomainP7Damping",
           "", "10setDampingEP6DomainP7Damping"),
        EL(const Vector &, getResistingForce, (), , NULL, "", "17getResistingForceEv"),
        EL(const Vector &, getResistingForceIncInertia, (), ,
           "_ZN7Element27getResistingForceIncInertiaEv", "", "27getResistingForceIncInertiaEv"),
        EL(Response *, setResponse, (const char **, int, OPS_Stream &), ,
           "_ZN7Element11setResponseEPPKciR10OPS_Stream", "", "11setResponseEPPKciR10OPS_Stream"),
        EL(int, getResponse, (int, Information &), , "_ZN7Element11getResponseEiR11Information",
           "", "11getResponseEiR11Information"),
        EL(int, getResponseSensitivity, (int, int, Information &), ,
           "_ZN7Element22getResponseSensitivityEiiR11Information", "",
           "22getResponseSensitivityEiiR11Information"),
        EL(int, addInertiaLoadSensitivityToUnbalance, (const Vector &, bool), ,
           "_ZN7Element36addInertiaLoadSensitivityToUnbalanceERK6Vectorb", "",
           "36addInertiaLoadSensitivityToUnbalanceERK6Vectorb"),
        EL(const Vector &, getResistingForceSensitivity, (int), ,
           "_ZN7Element28getResistingForceSensitivityEi", "", "28getResistingForceSensitivityEi"),
        EL(const Matrix &, getTangentStiffSensitivity, (int), ,
           "_ZN7Element26getTangentStiffSensitivityEi", "", "26getTangentStiffSensitivityEi"),
        EL(const Matrix &, getInitialStiffSensitivity, (int), ,
           "_ZN7Element26getInitialStiffSensitivityEi", "", "26getInitialStiffSensitivityEi"),
        EL(const Matrix &, getCommittedStiffSensitivity, (int), ,
           "_ZN7Element28getCommittedStiffSensitivityEi", "", "28getCommittedStiffSensitivityEi"),
        EL(const Matrix &, getDampSensitivity, (int), , "_ZN7Element18getDampSensitivityEi", "",
           "18getDampSensitivityEi"),
        EL(const Matrix &, getMassSensitivity, (int), , "_ZN7Element18getMassSensitivityEi", "",
           "18getMassSensitivityEi"),
        EL(int, commitSensitivity, (int, int), , "_ZN7Element17commitSensitivityEii", "",
           "17commitSensitivityEii"),
        EL(int, addResistingForceToNodalReaction, (int), ,
           "_ZN7Element32addResistingForceToNodalReactionEi", "",
           "32addResistingForceToNodalReactionEi"),
        EL(int, storePreviousK, (int), , "_ZN7Element14storePreviousKEi", "", "14storePreviousKEi"),
        EL(const Matrix *, getPreviousK, (int), , "_ZN7Element12getPreviousKEi", "",
           "12getPreviousKEi"),
        EL(void, onActivate, (), , "_ZN7Element10onActivateEv", "", "10onActivateEv"),
        EL(void, onDeactivate, (), , "_ZN7Element12onDeactivateEv", "", "12onDeactivateEv"),
    };
    *n = (int)(sizeof t / sizeof t[0]);
    for (int i = 0; i < *n; i++) {
        s[i] = t[i];
    }
}

#define MO(ret, name, params, cv, base, konst, tail)                                        \
    {#name, slot_of(static_cast<ret (MovableObject::*) params cv>(&MovableObject::name)), \
     base, konst, tail}

void movable_slots(SlotSpec *s, int *n) {
    const SlotSpec t[] = {
        MO(const char *, getClassType, (), const, "_ZNK13MovableObject12getClassTypeEv", "K",
           "12getClassTypeEv"),
        MO(int, sendSelf, (int, Channel &), , NULL, "", "8sendSelfEiR7Channel"),
        MO(int, recvSelf, (int, Channel &, FEM_ObjectBroker &), , NULL, "",
           "8recvSelfEiR7ChannelR16FEM_ObjectBroker"),
        MO(int, setParameter, (const char **, int, Parameter &), ,
           "_ZN13MovableObject12setParameterEPPKciR9Parameter", "", "12setParameterEPPKciR9Parameter"),
        MO(int, updateParameter, (int, Information &), ,
           "_ZN13MovableObject15updateParameterEiR11Information", "",
           "15updateParameterEiR11Information"),
        MO(int, activateParameter, (int), , "_ZN13MovableObject17activateParameterEi", "",
           "17activateParameterEi"),
        MO(int, setVariable, (const char *, Information &), ,
           "_ZN13MovableObject11setVariableEPKcR11Information", "",
           "11setVariableEPKcR11Information"),
        MO(int, getVariable, (const char *, Information &), ,
           "_ZN13MovableObject11getVariableEPKcR11Information", "",
           "11getVariableEPKcR11Information"),
    };
    *n = (int)(sizeof t / sizeof t[0]);
    for (int i = 0; i < *n; i++) {
        s[i] = t[i];
    }
}

/* The guard's report: one line per check. */
struct Report {
    std::string text;
    int mismatches;
    int checks;
    bool verbose;
    Report() : mismatches(0), checks(0), verbose(false) {}
    void ok(const std::string &what) {
        checks++;
        if (verbose) {
            text += "ok       " + what + "\n";
        }
    }
    void bad(const std::string &what) {
        checks++;
        mismatches++;
        text += "MISMATCH " + what + "\n";
    }
    void expect(bool cond, const std::string &what) {
        if (cond) {
            ok(what);
        } else {
            bad(what);
        }
    }
};

/* The name of the host symbol at `addr` (for the report). */
std::string name_at(const void *addr) {
    Dl_info info;
    if (addr != NULL && dladdr(addr, &info) != 0 && info.dli_sname != NULL) {
        return info.dli_sname;
    }
    return addr == NULL ? "(null)" : format("%p", addr);
}

/* Size in bytes of the host data symbol `name` (0 if unknown). */
size_t symbol_size(const char *name) {
    void *addr = host_sym(name);
    Dl_info info;
    void *extra = NULL;
    if (addr == NULL || dladdr1(addr, &info, &extra, RTLD_DL_SYMENT) == 0 || extra == NULL) {
        return 0;
    }
    return (size_t) static_cast<const ElfW(Sym) *>(extra)->st_size;
}

/* Checks the vtable `vt` (at slot 0) of host class `cls` (mangled length-prefixed class
   name, e.g. "11TwoNodeLink", or NULL for Element's own table) against our slots. */
void check_slots(Report &r, const char *table, void *const *vt, const SlotSpec *s, int n,
                 const char *cls, long shift) {
    void *pure = host_sym("__cxa_pure_virtual");
    for (int i = 0; i < n; i++) {
        long slot = s[i].ours + shift;
        std::string what =
            format("%s slot %ld (%s, our declaration)", table, s[i].ours, s[i].what);
        if (s[i].ours < 0) {
            r.bad(what + ": not a virtual function in our declaration");
            continue;
        }
        void *found = vt[slot];
        void *base = s[i].base != NULL ? host_sym(s[i].base) : pure;
        if (base == NULL) {
            r.bad(what + ": host symbol " + s[i].base + " not found");
            continue;
        }
        bool good = found == base;
        std::string want = s[i].base != NULL ? s[i].base : "__cxa_pure_virtual";
        if (cls != NULL) {
            std::string own = std::string("_ZN") + s[i].konst + cls + s[i].tail;
            void *override_ = host_sym(own.c_str());
            if (override_ != NULL && found == override_) {
                good = true;
            }
            if (s[i].base == NULL) {
                /* A concrete class must override a pure virtual. */
                good = override_ != NULL && found == override_;
                want = own;
            } else {
                want += " or " + own;
            }
        }
        if (good) {
            r.ok(what + " = " + name_at(found));
        } else {
            r.bad(what + ": host has " + name_at(found) + ", expected " + want);
        }
    }
}

/* ---- probes of the data layout (run only once every vtable check passed) ---- */

const unsigned char kCanary = 0xA5;

bool canary_intact(const unsigned char *p, size_t from, size_t to) {
    for (size_t i = from; i < to; i++) {
        if (p[i] != kCanary) {
            return false;
        }
    }
    return true;
}

/* A minimal concrete Element used only to probe the host's Element data layout. It has no
   data members of its own (what its virtuals return lives in `probe_data`), so it is
   exactly the host's 104 bytes: whatever the host writes past them lands in the canary
   bytes behind the object. */
struct ProbeData {
    Matrix *k;
    Vector *r;
    ID *ids;
    Node *nodes[2];
};
ProbeData probe_data = {NULL, NULL, NULL, {NULL, NULL}};

class AbiProbe : public Element {
  public:
    AbiProbe(int tag) : Element(tag, 4711) {}
    void Print(OPS_Stream &, int) {}
    int getNumExternalNodes() const { return 2; }
    const ID &getExternalNodes() { return *probe_data.ids; }
    Node **getNodePtrs() { return probe_data.nodes; }
    int getNumDOF() { return 2; }
    int revertToLastCommit() { return 0; }
    const Matrix &getTangentStiff() { return *probe_data.k; }
    const Matrix &getInitialStiff() { return *probe_data.k; }
    const Vector &getResistingForce() { return *probe_data.r; }
    int sendSelf(int, Channel &) { return -1; }
    int recvSelf(int, Channel &, FEM_ObjectBroker &) { return -1; }
#ifdef LRBOS_TEST_EXTRA_VIRTUAL
    int lrbosTestExtraSlot() { return 0; }
#endif
};

static_assert(sizeof(AbiProbe) == LRBOS_HOST_SIZEOF_ELEMENT, "the probe adds no data");

void probe_plain_classes(Report &r) {
    alignas(16) unsigned char buf[128];
    /* Vector(int) */
    memset(buf, kCanary, sizeof buf);
    Vector *v = new (buf) Vector(5);
    bool zeros = v->theData != NULL;
    for (int i = 0; zeros && i < 5; i++) {
        zeros = v->theData[i] == 0.0;
    }
    r.expect(v->sz == 5 && zeros && canary_intact(buf, sizeof(Vector), sizeof buf),
             "Vector(int): size, zeroed data, 24-byte extent");
    v->~Vector();
    /* Vector(double *, int) wraps without copying */
    double data[6] = {1, 2, 3, 4, 5, 6};
    memset(buf, kCanary, sizeof buf);
    v = new (buf) Vector(data, 6);
    r.expect(v->sz == 6 && v->theData == data && canary_intact(buf, sizeof(Vector), sizeof buf),
             "Vector(double *, int): wraps the caller's data");
    v->~Vector();
    r.expect(data[5] == 6.0, "Vector(double *, int): the wrapped data survives destruction");
    /* Matrix(int, int), column-major: (m * e0) must be the first column {1, 2}. */
    memset(buf, kCanary, sizeof buf);
    Matrix *m = new (buf) Matrix(2, 3);
    bool shape = m->numRows == 2 && m->numCols == 3 && m->dataSize >= 6 && m->data != NULL &&
                 canary_intact(buf, sizeof(Matrix), sizeof buf);
    r.expect(shape, "Matrix(int, int): rows, columns, 32-byte extent");
    if (shape) {
        for (int i = 0; i < 6; i++) {
            m->data[i] = i + 1.0;
        }
        Vector x(3), y(2);
        x.theData[0] = 1.0;
        y.addMatrixVector(0.0, *m, x, 1.0);
        r.expect(y.theData[0] == 1.0 && y.theData[1] == 2.0,
                 "Matrix storage is column-major (entry (i, j) at data[i + rows * j])");
    }
    m->~Matrix();
    /* ID(int) */
    memset(buf, kCanary, sizeof buf);
    ID *id = new (buf) ID(2);
    r.expect(id->sz == 2 && id->data != NULL && id->arraySize >= 2 &&
                 canary_intact(buf, sizeof(ID), sizeof buf),
             "ID(int): size, data, 24-byte extent");
    id->~ID();
}

void probe_element(Report &r) {
    if (probe_data.k == NULL) {
        probe_data.k = new Matrix(2, 2);
        probe_data.r = new Vector(2);
        probe_data.ids = new ID(2);
    }
    alignas(16) unsigned char buf[sizeof(AbiProbe) + 64];
    memset(buf, kCanary, sizeof buf);
    AbiProbe *p = new (buf) AbiProbe(97531);
    MovableObject *mo = p;
    DomainComponent *dc = p;
    long movable_offset = reinterpret_cast<unsigned char *>(mo) - buf;
    r.expect(movable_offset == LRBOS_HOST_OFFSET_MOVABLE,
             format("MovableObject base at offset %ld", movable_offset));
    r.expect(p->theTag == 97531, "Element(tag, classTag): tag at TaggedObject offset 8");
    r.expect(mo->MovableObject::getClassTag() == 4711 && mo->classTag == 4711 && mo->dbTag == 0,
             "Element(tag, classTag): class tag and db tag at MovableObject offsets 8, 12");
    Domain *fake = reinterpret_cast<Domain *>(&buf[0]);
    dc->DomainComponent::setDomain(fake);
    r.expect(p->theDomain == fake && dc->DomainComponent::getDomain() == fake,
             "DomainComponent: domain pointer at offset 32");
    dc->DomainComponent::setDomain(NULL);
    r.expect(p->alphaM == 0.0 && p->betaK == 0.0 && p->betaK0 == 0.0 && p->betaKc == 0.0 &&
                 p->Kc == NULL,
             "Element(tag, classTag): Rayleigh factors start at zero, no Kc");
    p->Element::setRayleighDampingFactors(1.5, 2.5, 3.5, 4.5);
    r.expect(p->alphaM == 1.5 && p->betaK == 2.5 && p->betaK0 == 3.5 && p->betaKc == 4.5,
             "Element: alphaM, betaK, betaK0, betaKc at offsets 40, 48, 56, 64");
    r.expect(p->Kc != NULL && p->Kc->numRows == 2,
             "Element: committed stiffness Kc (for betaKc) at offset 72");
    r.expect(p->isActive() == p->is_this_element_active && p->is_this_element_active,
             "Element: active flag at offset 100");
    r.expect(canary_intact(buf, sizeof(AbiProbe), sizeof buf),
             "Element: the host writes nothing past its 104 bytes");
    /* ElementResponse extent (80 bytes in the host). */
    alignas(16) unsigned char rbuf[kResponseAlloc];
    memset(rbuf, kCanary, sizeof rbuf);
    Vector shape(3);
    ElementResponse *er = new (rbuf) ElementResponse(p, 7, shape);
    r.expect(canary_intact(rbuf, LRBOS_HOST_SIZEOF_ELEMENT_RESPONSE, sizeof rbuf) &&
                 typeinfo_of(er) == host_sym("_ZTI15ElementResponse"),
             "ElementResponse(Element *, int, const Vector &): 80-byte host object");
    er->~ElementResponse();
    p->~AbiProbe();
}

std::string g_host_path;

} // namespace

/* ============================================================ exported C API == */

/* Path of the host library this shim is bound to (the object defining ops_getdomain_), or
   "" if unknown. The loader compares it with openseespylinux.opensees.__file__. */
LRBOS_EXPORT const char *lrbos_host_path(void) {
    Dl_info info;
    if (g_host_path.empty() && dladdr(reinterpret_cast<void *>(&ops_getdomain_), &info) != 0 &&
        info.dli_fname != NULL) {
        g_host_path = info.dli_fname;
    }
    return g_host_path.c_str();
}

/* The runtime ABI guard. Compares every vtable slot of our declarations with the loaded
   host (Element's own vtable, its MovableObject secondary vtable, the vtable of the
   concrete host element TwoNodeLink, the vtable sizes), probes the data layout of Element,
   Vector, Matrix, ID and ElementResponse, discovers the OPS_Stream output slot, and checks
   the liblrb ABI version. Returns the number of mismatches (0 = the layout is the one this
   shim was built for) and writes a report (every check with `verbose`, else only the
   mismatches) into `report`. `shift` is a TEST HOOK: a non-zero value shifts the expected
   slot table by that many slots, as a stale declaration would; such a check can never
   pass. Elements can only be added after a passing call with shift 0. */
LRBOS_EXPORT int lrbos_abi_check(int verbose, int shift, char *report, size_t report_len) {
    Report r;
    r.verbose = verbose != 0;
    g_guard_passed = false;
    if (host_handle() == NULL) {
        r.bad("the host library (the object defining ops_getdomain_) cannot be found");
        copy_out(r.text, report, report_len);
        return r.mismatches;
    }
    r.ok(std::string("host library ") + lrbos_host_path());
    r.expect(lrb_abi_version() == LRB_ABI_VERSION,
             format("liblrb ABI version %#x (built against %#x)", lrb_abi_version(),
                    (unsigned)LRB_ABI_VERSION));

    SlotSpec el[64], mo[16];
    int nel = 0, nmo = 0;
    element_slots(el, &nel);
    movable_slots(mo, &nmo);
    long max_slot = -1;
    for (int i = 0; i < nel; i++) {
        max_slot = el[i].ours > max_slot ? el[i].ours : max_slot;
    }
    r.expect(max_slot + 1 == LRBOS_HOST_ELEMENT_SLOTS && nel == LRBOS_HOST_ELEMENT_SLOTS - 2,
             format("our Element declaration has %ld virtual slots (host: %d)", max_slot + 1,
                    LRBOS_HOST_ELEMENT_SLOTS));

    void *const *el_vt = static_cast<void *const *>(host_sym("_ZTV7Element"));
    void *const *link_vt = static_cast<void *const *>(host_sym("_ZTV11TwoNodeLink"));
    void *el_ti = host_sym("_ZTI7Element");
    if (el_vt == NULL || link_vt == NULL || el_ti == NULL) {
        r.bad("host vtables _ZTV7Element / _ZTV11TwoNodeLink or typeinfo _ZTI7Element not "
              "found");
        copy_out(r.text, report, report_len);
        return r.mismatches;
    }
    int before = r.mismatches;
    /* Element's primary table: 45 slots, then the MovableObject secondary table, whose
       offset-to-top is -16 and whose typeinfo is Element's; 59 words in all. */
    const long sec = 2 + LRBOS_HOST_ELEMENT_SLOTS + shift;
    r.expect(symbol_size("_ZTV7Element") ==
                 (size_t)(2 + LRBOS_HOST_ELEMENT_SLOTS + 2 + LRBOS_HOST_MOVABLE_SLOTS) *
                     sizeof(void *),
             format("size of the host's Element vtable: %zu bytes", symbol_size("_ZTV7Element")));
    r.expect(reinterpret_cast<intptr_t>(el_vt[sec]) == -LRBOS_HOST_OFFSET_MOVABLE &&
                 el_vt[sec + 1] == el_ti,
             "Element vtable: the MovableObject secondary table follows the 45th slot");
    check_slots(r, "Element", el_vt + 2, el, nel, NULL, shift);
    check_slots(r, "Element/MovableObject", el_vt + sec + 2, mo, nmo, NULL, 0);
    check_slots(r, "TwoNodeLink", link_vt + 2, el, nel, "11TwoNodeLink", shift);
    bool vtables_ok = r.mismatches == before;

    /* The data layout (runs host code on probe objects: only once the slots agree). */
    if (vtables_ok) {
        probe_plain_classes(r);
        probe_element(r);
    } else {
        r.bad("data-layout probes skipped: the vtable layout differs");
    }

    /* OPS_Stream::operator<<(const char *): discover its slot for Print, in the vtables of
       the two concrete streams Print meets (opserr / printModel and -file): the base class's
       operators are folded into one function by the host's linker, its overrides are not. */
    g_stream_cstr_slot = -1;
    const char *streams[2][2] = {{"_ZTV14StandardStream", "_ZN14StandardStreamlsEPKc"},
                                 {"_ZTV14DataFileStream", "_ZN14DataFileStreamlsEPKc"}};
    int slots[2] = {-1, -1};
    for (int k = 0; k < 2; k++) {
        void *const *vt = static_cast<void *const *>(host_sym(streams[k][0]));
        void *put = host_sym(streams[k][1]);
        size_t words = symbol_size(streams[k][0]) / sizeof(void *);
        int found = 0;
        for (size_t i = 2; vt != NULL && put != NULL && i < words; i++) {
            if (vt[i] == put) {
                slots[k] = (int)i - 2;
                found++;
            }
        }
        r.expect(found == 1, format("%s: operator<<(const char *) found once, slot %d",
                                    streams[k][0], slots[k]));
        if (found != 1) {
            slots[k] = -2 - k;
        }
    }
    r.expect(slots[0] == slots[1] && slots[0] >= 0,
             "OPS_Stream::operator<<(const char *) has the same slot in both streams");
    if (slots[0] == slots[1] && slots[0] >= 0) {
        g_stream_cstr_slot = slots[0];
    }

    /* The interpreter's domain is a plain Domain (its methods are called by symbol). */
    Domain *d = ops_getdomain_();
    r.expect(d != NULL && typeinfo_of(d) == host_sym("_ZTI6Domain"),
             "the interpreter's domain is a plain Domain");

    g_guard_passed = shift == 0 && r.mismatches == 0;
    std::string head = format("lead-rubber OpenSees ABI guard: %d checks, %d mismatches\n",
                              r.checks, r.mismatches);
    copy_out(head + r.text, report, report_len);
    return r.mismatches;
}

/* Everything needed to make one element (filled by the Python loader). */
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
} lrbos_element_spec;

/* Error categories of lrbos_add_element (the Python loader maps them to exceptions). */
#define LRBOS_ERR_GUARD 1   /* the ABI guard has not passed */
#define LRBOS_ERR_MODEL 2   /* nodes, DOFs, tag */
#define LRBOS_ERR_PARAMS 3  /* bearing parameters */
#define LRBOS_ERR_GEOMETRY 4 /* geometry (orientation, shear distance, springs) */
#define LRBOS_ERR_HOST 5    /* the domain refused the element */

/* Makes one element and adds it to the interpreter's domain. Returns 0, or one of the
   LRBOS_ERR_* codes with a message in `err`. */
LRBOS_EXPORT int lrbos_add_element(const lrbos_element_spec *s, char *err, size_t err_len) {
    if (!g_guard_passed) {
        copy_out("the OpenSees ABI guard has not passed (lrbos_abi_check): refusing to add "
                 "elements",
                 err, err_len);
        return LRBOS_ERR_GUARD;
    }
    if (s == NULL || (s->ndm != 0 && s->ndm != 2 && s->ndm != 3)) {
        copy_out("ndm must be 2, 3 or 0 (from the nodes)", err, err_len);
        return LRBOS_ERR_MODEL;
    }
    Domain *d = ops_getdomain_();
    if (d == NULL || typeinfo_of(d) != host_sym("_ZTI6Domain")) {
        copy_out("the interpreter's domain is not available", err, err_len);
        return LRBOS_ERR_HOST;
    }
    int ndm = s->ndm;
    if (ndm == 0) {
        Node *n = d->getNode(s->node_i);
        ndm = n != NULL && typeinfo_of(n) == host_sym("_ZTI4Node") ? n->getCrds().sz : 0;
        if (n != NULL && ndm != 2 && ndm != 3) {
            copy_out(format("node %d has %d coordinates; the element needs a 2-D or a 3-D model",
                            s->node_i, ndm),
                     err, err_len);
            return LRBOS_ERR_MODEL;
        }
        ndm = ndm == 0 ? 2 : ndm; /* a missing node is reported below */
    }
    const int ndf = ndm == 2 ? 3 : 6;
    if (d->getElement(s->tag) != NULL) {
        copy_out(format("element %d already exists", s->tag), err, err_len);
        return LRBOS_ERR_MODEL;
    }
    Node *nodes[2];
    const int tags[2] = {s->node_i, s->node_j};
    double x[2][3] = {{0, 0, 0}, {0, 0, 0}};
    for (int i = 0; i < 2; i++) {
        nodes[i] = d->getNode(tags[i]);
        if (nodes[i] == NULL) {
            copy_out(format("node %d does not exist (define both nodes before the element)",
                            tags[i]),
                     err, err_len);
            return LRBOS_ERR_MODEL;
        }
        if (typeinfo_of(nodes[i]) != host_sym("_ZTI4Node")) {
            copy_out(format("node %d is not a plain Node", tags[i]), err, err_len);
            return LRBOS_ERR_HOST;
        }
        const Vector &c = nodes[i]->getCrds();
        if (c.sz != ndm || nodes[i]->getNumberDOF() != ndf) {
            copy_out(format("node %d has %d coordinates and %d DOFs; the %d-D element needs %d "
                            "and %d (model('basic', '-ndm', %d, '-ndf', %d))",
                            tags[i], c.sz, nodes[i]->getNumberDOF(), ndm, ndm, ndf, ndm, ndf),
                     err, err_len);
            return LRBOS_ERR_MODEL;
        }
        for (int k = 0; k < ndm; k++) {
            x[i][k] = c.theData[k];
        }
    }

    lrb_params *p = NULL;
    lrb_status rc;
    switch (s->params_kind) {
    case 0: {
        std::string name(s->text != NULL ? s->text : "", s->text != NULL ? s->text_len : 0);
        rc = lrb_params_preset(name.c_str(), &p);
        break;
    }
    case 1:
        rc = lrb_params_from_toml(s->text, s->text_len, &p);
        break;
    case 2:
        rc = lrb_params_from_json(s->text, s->text_len, &p);
        break;
    case 3:
        rc = lrb_params_from_values(s->values, s->n_values, &p);
        break;
    default:
        copy_out("unknown parameter source", err, err_len);
        return LRBOS_ERR_PARAMS;
    }
    if (rc != LRB_OK) {
        copy_out(lrb_message(), err, err_len);
        return LRBOS_ERR_PARAMS;
    }
    if (!(s->mass >= 0.0) || !std::isfinite(s->mass)) {
        lrb_params_free(p);
        copy_out(format("mass = %g must be finite and >= 0", s->mass), err, err_len);
        return LRBOS_ERR_GEOMETRY;
    }

    lrb_element *e = NULL;
    if (ndm == 2) {
        lrb_geometry2d g;
        for (int k = 0; k < 2; k++) {
            g.node_i[k] = x[0][k];
            g.node_j[k] = x[1][k];
            g.orientation[k] = s->has_orient_x ? s->orient_x[k] : 0.0;
        }
        g.shear_distance = s->shear_dist;
        g.rotational_stiffness = s->rot_stiffness;
        rc = lrb_element_new_2d(p, &g, &e);
    } else {
        lrb_geometry3d g;
        for (int k = 0; k < 3; k++) {
            g.node_i[k] = x[0][k];
            g.node_j[k] = x[1][k];
            g.orientation[k] = s->has_orient_x ? s->orient_x[k] : 0.0;
            g.local_y[k] = s->has_orient_y ? s->orient_y[k] : 0.0;
        }
        g.shear_distance = s->shear_dist;
        g.rotational_stiffness = s->rot_stiffness;
        g.torsional_stiffness = s->tor_stiffness;
        rc = lrb_element_new_3d(p, &g, &e);
    }
    lrb_params_free(p); /* the element keeps its own reference */
    if (rc != LRB_OK) {
        copy_out(lrb_message(), err, err_len);
        return LRBOS_ERR_GEOMETRY;
    }
    LeadRubberElement *ele =
        new LeadRubberElement(s->tag, ndm, s->node_i, s->node_j, e, s->mass, s->do_rayleigh != 0);
    if (!d->addElement(ele)) {
        delete ele;
        copy_out(format("the domain refused element %d", s->tag), err, err_len);
        return LRBOS_ERR_HOST;
    }
    return 0;
}

/* The last failure message of element `tag` ("" if none or not ours). */
LRBOS_EXPORT size_t lrbos_element_last_error(int tag, char *buf, size_t len) {
    LeadRubberElement *e = find_element(tag);
    if (e == NULL) {
        copy_out("", buf, len);
        return 0;
    }
    copy_out(e->lastError(), buf, len);
    return e->lastError().size();
}

/* Whether element `tag` of the domain is one of ours (and still alive). */
LRBOS_EXPORT int lrbos_is_lead_rubber_element(int tag) { return find_element(tag) != NULL; }

/* Number of live elements made by this library (wipe and remove delete them). */
LRBOS_EXPORT int lrbos_live_elements(void) { return (int)g_live.size(); }

/* Counter of state determinations (element update() calls), for cost measurements. */
LRBOS_EXPORT long long lrbos_state_determinations(void) { return g_state_determinations; }
LRBOS_EXPORT void lrbos_reset_state_determinations(void) {
    g_state_determinations = 0;
    g_element_ns = 0;
}

/* Timing of the time spent in liblrb (off by default). */
LRBOS_EXPORT void lrbos_set_timing(int on) { g_timing = on; }
LRBOS_EXPORT double lrbos_element_seconds(void) { return 1e-9 * (double)g_element_ns; }

/* Warnings on stderr when a state determination fails (1, the default) or not (0). */
LRBOS_EXPORT void lrbos_set_warnings(int on) { g_warnings = on; }
