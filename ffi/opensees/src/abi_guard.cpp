/*
 * abi_guard.cpp -- the runtime ABI guard.
 *
 * The shim is compiled against our own declarations of one binary layout of the host
 * (ops_min_abi.h, layout LRBOS_LAYOUT of lead_rubber_opensees/_layouts.py). Before any element is made, the guard compares that
 * layout with the loaded host: every virtual slot of our Element declaration with the
 * host's Element vtable (and its MovableObject secondary table) and with the vtable of a
 * concrete host element (TwoNodeLink), the vtable sizes, then -- only when the slots agree
 * -- the data layout of Vector, Matrix, ID, Element and ElementResponse on probe objects.
 * It also discovers the OPS_Stream output slot that Print uses, and checks the liblrb ABI
 * version, the interpreter's domain and the slot of Domain::getCurrentTime (which the
 * element calls by symbol for the step's time increment). lrbos_add_element refuses until a guard with
 * shift 0 has passed with no mismatch.
 */
#include "shim_internal.h"

#include <dlfcn.h>
#include <link.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>

static_assert(sizeof(Vector) == 24, "Vector layout");
static_assert(sizeof(Matrix) == 32, "Matrix layout");
static_assert(sizeof(ID) == 24, "ID layout");
static_assert(sizeof(Element) == LRBOS_HOST_SIZEOF_ELEMENT, "Element layout");
static_assert(sizeof(ElementResponse) == LRBOS_HOST_SIZEOF_ELEMENT_RESPONSE,
              "ElementResponse layout");

namespace lrbos {

bool g_guard_passed = false;

namespace {

/* ------------------------------------------------------ our slot tables -- */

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
    /* What a pure virtual slot holds in the host: __cxa_pure_virtual, or NULL where the
       host has none to look up. The compiler references __cxa_pure_virtual weakly, so an
       executable linked with -static-libstdc++ (the CMake build of Tcl OpenSees) has 0 in
       its pure slots; a shared library (openseespy's) has the libstdc++ function. */
    void *pure = host_sym("__cxa_pure_virtual");
    const char *pure_name = pure != NULL ? "__cxa_pure_virtual" : "0 (no __cxa_pure_virtual)";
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
        if (base == NULL && s[i].base != NULL) {
            r.bad(what + ": host symbol " + s[i].base + " not found");
            continue;
        }
        bool good = found == base;
        std::string want = s[i].base != NULL ? s[i].base : pure_name;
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

/* ---------------------------------------------------- the guard's steps -- */

/* Our slot tables (element_slots, movable_slots). */
struct OurSlots {
    SlotSpec el[64], mo[16];
    int nel, nmo;
    OurSlots() : nel(0), nmo(0) {
        element_slots(el, &nel);
        movable_slots(mo, &nmo);
    }
};

/* The host's vtables and typeinfo the slot checks compare with. */
struct HostTables {
    void *const *element;       /* _ZTV7Element */
    void *const *two_node_link; /* _ZTV11TwoNodeLink */
    void *element_typeinfo;     /* _ZTI7Element */
};

/* The liblrb this shim is linked with has the ABI version it was compiled against. */
void check_liblrb_version(Report &r) {
    r.expect(lrb_abi_version() == LRB_ABI_VERSION,
             format("liblrb ABI version %#x (built against %#x)", lrb_abi_version(),
                    (unsigned)LRB_ABI_VERSION));
}

/* Our Element declaration has as many virtual slots as the host's, and every one of them
   is in our table. */
void check_declared_slot_count(Report &r, const OurSlots &ours) {
    long max_slot = -1;
    for (int i = 0; i < ours.nel; i++) {
        max_slot = ours.el[i].ours > max_slot ? ours.el[i].ours : max_slot;
    }
    r.expect(max_slot + 1 == LRBOS_HOST_ELEMENT_SLOTS &&
                 ours.nel == LRBOS_HOST_ELEMENT_SLOTS - 2,
             format("our Element declaration has %ld virtual slots (host: %d)", max_slot + 1,
                    LRBOS_HOST_ELEMENT_SLOTS));
}

/* Looks the host's tables up; false (and a mismatch) if one is missing. */
bool find_host_tables(Report &r, HostTables *t) {
    t->element = static_cast<void *const *>(host_sym("_ZTV7Element"));
    t->two_node_link = static_cast<void *const *>(host_sym("_ZTV11TwoNodeLink"));
    t->element_typeinfo = host_sym("_ZTI7Element");
    if (t->element == NULL || t->two_node_link == NULL || t->element_typeinfo == NULL) {
        r.bad("host vtables _ZTV7Element / _ZTV11TwoNodeLink or typeinfo _ZTI7Element not "
              "found");
        return false;
    }
    return true;
}

/* Compares every slot of our declarations with the host's tables (`shift` is the test
   hook of lrbos_abi_check); true when they all agree. */
bool check_vtables(Report &r, const HostTables &t, const OurSlots &ours, int shift) {
    int before = r.mismatches;
    /* Element's primary table: 45 slots, then the MovableObject secondary table, whose
       offset-to-top is -16 and whose typeinfo is Element's; 59 words in all. */
    const long sec = 2 + LRBOS_HOST_ELEMENT_SLOTS + shift;
    r.expect(symbol_size("_ZTV7Element") ==
                 (size_t)(2 + LRBOS_HOST_ELEMENT_SLOTS + 2 + LRBOS_HOST_MOVABLE_SLOTS) *
                     sizeof(void *),
             format("size of the host's Element vtable: %zu bytes", symbol_size("_ZTV7Element")));
    r.expect(reinterpret_cast<intptr_t>(t.element[sec]) == -LRBOS_HOST_OFFSET_MOVABLE &&
                 t.element[sec + 1] == t.element_typeinfo,
             "Element vtable: the MovableObject secondary table follows the 45th slot");
    check_slots(r, "Element", t.element + 2, ours.el, ours.nel, NULL, shift);
    check_slots(r, "Element/MovableObject", t.element + sec + 2, ours.mo, ours.nmo, NULL, 0);
    check_slots(r, "TwoNodeLink", t.two_node_link + 2, ours.el, ours.nel, "11TwoNodeLink",
                shift);
    return r.mismatches == before;
}

/* The data layout (runs host code on probe objects: only once the slots agree). */
void check_data_layout(Report &r, bool vtables_ok) {
    if (vtables_ok) {
        probe_plain_classes(r);
        probe_element(r);
    } else {
        r.bad("data-layout probes skipped: the vtable layout differs");
    }
}

/* OPS_Stream::operator<<(const char *): discovers its slot for Print (g_stream_cstr_slot),
   in the vtables of the two concrete streams Print meets (opserr / printModel and -file):
   the base class's operators are folded into one function by the host's linker, its
   overrides are not. */
void discover_stream_slot(Report &r) {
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
}

/* The Channel methods sendSelf/recvSelf call (Channel::sendID and recvID, pure in
   Channel): their slots are discovered in the vtables of the concrete channels the host has -- the database channel FileDatastore (database 'File', save,
   restore) and the socket and MPI channels of the parallel interpreters -- and must be
   found exactly once in each and agree (g_channel_slots; -1 = unknown, sendSelf and
   recvSelf then refuse). The typeinfo of each class is kept: sendSelf and recvSelf call
   only through a channel of one of these classes. */
void discover_channel_slots(Report &r) {
    static const char *const classes[kChannelClasses] = {"13FileDatastore", "10TCP_Socket",
                                                         "10UDP_Socket", "11MPI_Channel"};
    static const char *const methods[kChannelMethods] = {"6sendIDEiiRK2IDP14ChannelAddress",
                                                         "6recvIDEiiR2IDP14ChannelAddress"};
    for (int m = 0; m < kChannelMethods; m++) {
        g_channel_slots[m] = -1;
    }
    for (int c = 0; c < kChannelClasses; c++) {
        g_channel_typeinfo[c] = NULL;
    }
    int agreed[kChannelMethods];
    bool all = true;
    for (int m = 0; m < kChannelMethods; m++) {
        agreed[m] = -1;
        for (int c = 0; c < kChannelClasses; c++) {
            const std::string table = std::string("_ZTV") + classes[c];
            const std::string fn = std::string("_ZN") + classes[c] + methods[m];
            void *const *vt = static_cast<void *const *>(host_sym(table.c_str()));
            void *impl = host_sym(fn.c_str());
            size_t words = symbol_size(table.c_str()) / sizeof(void *);
            int found = 0, slot = -1;
            for (size_t i = 2; vt != NULL && impl != NULL && i < words; i++) {
                if (vt[i] == impl) {
                    slot = (int)i - 2;
                    found++;
                }
            }
            r.expect(found == 1, format("%s: %s found once, slot %d", table.c_str(),
                                        fn.c_str(), slot));
            if (found != 1 || (agreed[m] >= 0 && slot != agreed[m])) {
                all = false;
            }
            if (found == 1 && agreed[m] < 0) {
                agreed[m] = slot;
            }
            r.expect(found == 1 && slot == agreed[m],
                     format("%s: slot %d agrees with the other channels (%d)", fn.c_str(), slot,
                            agreed[m]));
        }
    }
    for (int c = 0; c < kChannelClasses; c++) {
        const std::string ti = std::string("_ZTI") + classes[c];
        g_channel_typeinfo[c] = host_sym(ti.c_str());
        r.expect(g_channel_typeinfo[c] != NULL, "typeinfo " + ti + " found");
        all = all && g_channel_typeinfo[c] != NULL;
    }
    if (all) {
        for (int m = 0; m < kChannelMethods; m++) {
            g_channel_slots[m] = agreed[m];
        }
    }
}

/* The interpreter's domain is a plain Domain (its methods are called by symbol). */
void check_domain(Report &r) {
    Domain *d = ops_getdomain_();
    r.expect(d != NULL && typeinfo_of(d) == host_sym("_ZTI6Domain"),
             "the interpreter's domain is a plain Domain");
}

/* Domain::getCurrentTime() const, the time update() passes on as the step's dt: called by
   its symbol (a non-virtual declaration), so the call is the one a virtual call would make
   only if the host's Domain vtable -- and the interpreter's domain's own table -- hold that
   very function in its slot (LRBOS_HOST_DOMAIN_SLOT_CURRENT_TIME, 43 in layout v1).
   Checked here by symbol name, as the Element slots are; and our declaration must bind to
   that symbol (a wrong qualifier would name another function). */
void check_domain_time(Report &r) {
    const char *sym = "_ZNK6Domain14getCurrentTimeEv";
    const long slot = LRBOS_HOST_DOMAIN_SLOT_CURRENT_TIME;
    void *fn = host_sym(sym);
    void *const *vt = static_cast<void *const *>(host_sym("_ZTV6Domain"));
    if (fn == NULL || vt == NULL) {
        r.bad(format("host symbol %s or vtable _ZTV6Domain not found", sym));
        return;
    }
    size_t words = symbol_size("_ZTV6Domain") / sizeof(void *);
    if (words < (size_t)(2 + slot + 1)) {
        r.bad(format("host's Domain vtable has %zu words, slot %ld needs %ld", words, slot,
                     2 + slot + 1));
        return;
    }
    r.expect(vt[2 + slot] == fn,
             format("Domain slot %ld (getCurrentTime, our declaration) = %s", slot,
                    name_at(vt[2 + slot]).c_str()));
    Domain *d = ops_getdomain_();
    if (d != NULL) {
        void *const *own = *reinterpret_cast<void *const *const *>(d);
        r.expect(own[slot] == fn,
                 format("the interpreter's domain: slot %ld = %s (its getCurrentTime is "
                        "Domain's)",
                        slot, name_at(own[slot]).c_str()));
    }
    double (Domain::*ours)() const = &Domain::getCurrentTime;
    struct {
        void *ptr;
        ptrdiff_t adj;
    } rep;
    static_assert(sizeof ours == sizeof rep, "Itanium pointer-to-member layout");
    memcpy(&rep, &ours, sizeof rep);
    r.expect(rep.ptr == fn && rep.adj == 0,
             format("our Domain::getCurrentTime binds to %s", name_at(rep.ptr).c_str()));
    if (d != NULL) {
        double t = d->getCurrentTime();
        r.expect(std::isfinite(t),
                 format("the interpreter's domain time is finite (%g)", t));
    }
}

} // namespace

int run_abi_guard(bool verbose, int shift, std::string *report) {
    Report r;
    r.verbose = verbose;
    g_guard_passed = false;
    if (host_handle() == NULL) {
        r.bad("the host library (the object defining ops_getdomain_) cannot be found");
        *report = r.text;
        return r.mismatches;
    }
    r.ok("host library " + host_path());
    check_liblrb_version(r);
    OurSlots ours;
    check_declared_slot_count(r, ours);
    HostTables tables;
    if (!find_host_tables(r, &tables)) {
        *report = r.text;
        return r.mismatches;
    }
    bool vtables_ok = check_vtables(r, tables, ours, shift);
    check_data_layout(r, vtables_ok);
    discover_stream_slot(r);
    discover_channel_slots(r);
    check_domain(r);
    check_domain_time(r);

    g_guard_passed = shift == 0 && r.mismatches == 0;
    *report = format("lead-rubber OpenSees ABI guard (layout %d): %d checks, %d mismatches\n",
                     LRBOS_LAYOUT, r.checks, r.mismatches) +
              r.text;
    return r.mismatches;
}

} // namespace lrbos
