/*
 * element.cpp -- LeadRubberElement, the bearing as an OpenSees Element: topology, state
 * determination (update / commit / revert), stiffness, mass, damping and forces, element
 * responses, and Print. Every computation is liblrb's (include/lrb.h); this class maps
 * OpenSees's calls onto the element handle and keeps the host's matrices and vectors.
 */
#include "shim_internal.h"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

namespace lrbos {

int g_warnings = 1;
long long g_state_determinations = 0;
int g_timing = 0;
long long g_element_ns = 0;
std::set<LeadRubberElement *> g_live;

namespace {

const int kClassTag = 0x4c5242; /* "LRB": no OpenSees class tag is this large */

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

/* The shortest decimal form of `x` that reads back as the same double (in positional
   notation where %g would use an exponent for a whole number: 30, not 3e+01). */
std::string shortest(double x) {
    char buf[40];
    int digits = 1;
    for (; digits < 17; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, x);
        if (strtod(buf, NULL) == x) {
            break;
        }
    }
    const double a = fabs(x);
    if (a >= 1.0 && a < 1e15) {
        const int whole = (int)floor(log10(a)) + 1;
        digits = whole > digits ? whole : digits;
    }
    snprintf(buf, sizeof buf, "%.*g", digits, x);
    return buf;
}

/* "  shearDist: ... rotStiffness: ... [torStiffness: ...]" (kN mm/rad). */
std::string geometry_text(const BearingDescription &b, int ndm) {
    std::string text = format("  shearDist: %g rotStiffness: ", b.shear_dist);
    text += b.rot_stiffness < 0.0
                ? format("%g (the parameters' k_theta)", b.info.rotational_stiffness)
                : format("%g", b.rot_stiffness);
    if (ndm == 3) {
        text += b.tor_stiffness < 0.0 ? " torStiffness: G0 J / Tr"
                                      : format(" torStiffness: %g", b.tor_stiffness);
    }
    return text + "\n";
}

/* The names of the force and length units of a unit-system label "F-L-s". */
struct UnitNames {
    std::string f, l, stress, stiffness;
    explicit UnitNames(const char *label) {
        const std::string s = label != NULL ? label : "kN-mm-s";
        const size_t a = s.find('-'), b = s.find('-', a + 1);
        f = s.substr(0, a);
        l = s.substr(a + 1, b - a - 1);
        stress = f + "/" + l + "^2";
        stiffness = f + "/" + l;
    }
};

/* The parameters by section of the schema (in the element's units), the derived
   quantities, and the flat values (lrb_params_from_values order, shortest round-trip
   form). */
std::string parameters_text(const BearingDescription &b) {
    const double *v = b.values;
    const UnitNames u(b.units);
    const char *L = u.l.c_str(), *S = u.stress.c_str(), *K = u.stiffness.c_str();
    std::string text = format("  units: %s\n", b.units);
    text += format("  geometry: outer_diameter %g %s, inner_diameter %g %s, "
                   "rubber_layer_thickness %g %s, rubber_layers %g, shim_thickness %g %s\n",
                   v[0], L, v[1], L, v[2], L, v[3], v[4], L);
    std::string shape = v[6] == LRB_SHAPE_FACTOR_HOLE_FREE     ? std::string("hole-free")
                        : v[6] == LRB_SHAPE_FACTOR_LEAD_FILLED ? std::string("lead-filled")
                                                               : format("%g", v[6]);
    std::string bulk = v[7] == 0.0 ? std::string("incompressible") : format("%g %s", v[7], S);
    std::string cavitation = v[9] == 0.0 ? std::string("3 G0") : format("%g %s", v[9], S);
    text += format("  rubber: shear_modulus %g %s, shape_factor %s, bulk_modulus %s, "
                   "shear_softening %g, cavitation_stress %s, tension_post_yield_ratio %g\n",
                   v[5], S, shape.c_str(), bulk.c_str(), v[8], cavitation.c_str(), v[10]);
    text += format("  section: springs %g\n", v[11]);
    text += v[12] == 0.0 ? std::string("  lead: none\n")
                         : format("  lead: stiffness %g %s, alpha %g, yield_displacement %g "
                                  "%s, exponent %g, beta %g, gamma %g\n",
                                  v[12], K, v[13], v[14], L, v[15], v[16], v[17]);
    const lrb_bearing_info &d = b.info;
    const char *F = u.f.c_str();
    text += format("  derived: height %g %s, rubber_thickness %g %s, bonded_area %g %s^2, "
                   "shear_stiffness %g %s, rotational_stiffness %g %s %s/rad, "
                   "critical_load %g %s, characteristic_strength %g %s\n",
                   d.height, L, d.rubber_thickness, L, d.bonded_area, L, d.shear_stiffness, K,
                   d.rotational_stiffness, F, L, d.critical_load, F,
                   d.characteristic_strength, F);
    text += "  flat values:";
    for (int i = 0; i < LRB_PARAM_VALUES_LEN; i++) {
        text += " " + shortest(v[i]);
    }
    return text + "\n";
}

/* ", \"shearDist\": ..., \"rotStiffness\": ...[, \"torStiffness\": ...]" (the effective
   bending stiffness; torsion null for G0 J / Tr). */
std::string geometry_json(const BearingDescription &b, int ndm) {
    const double rot =
        b.rot_stiffness < 0.0 ? b.info.rotational_stiffness : b.rot_stiffness;
    std::string text = ", \"shearDist\": " + shortest(b.shear_dist) +
                       ", \"rotStiffness\": " + shortest(rot);
    if (ndm == 3) {
        text += ", \"torStiffness\": " +
                (b.tor_stiffness < 0.0 ? std::string("null") : shortest(b.tor_stiffness));
    }
    return text;
}

/* ", \"params\": {...}, \"flatValues\": [...]": the parameter schema's sections (optional
   fields only when set, "lead" only with a lead core) and the flat array. */
std::string parameters_json(const BearingDescription &b) {
    const double *v = b.values;
    std::string shape = v[6] == LRB_SHAPE_FACTOR_HOLE_FREE     ? std::string("\"hole-free\"")
                        : v[6] == LRB_SHAPE_FACTOR_LEAD_FILLED ? std::string("\"lead-filled\"")
                                                               : shortest(v[6]);
    std::string text = std::string(", \"params\": {\"units\": \"") + b.units +
                       "\", \"geometry\": {";
    text += "\"outer_diameter\": " + shortest(v[0]) + ", \"inner_diameter\": " +
            shortest(v[1]) + ", \"rubber_layer_thickness\": " + shortest(v[2]) +
            ", \"rubber_layers\": " + shortest(v[3]) + ", \"shim_thickness\": " +
            shortest(v[4]) + "}, \"rubber\": {\"shear_modulus\": " + shortest(v[5]) +
            ", \"shape_factor\": " + shape;
    if (v[7] != 0.0) {
        text += ", \"bulk_modulus\": " + shortest(v[7]);
    }
    text += ", \"shear_softening\": " + shortest(v[8]);
    if (v[9] != 0.0) {
        text += ", \"cavitation_stress\": " + shortest(v[9]);
    }
    text += ", \"tension_post_yield_ratio\": " + shortest(v[10]) +
            "}, \"section\": {\"springs\": " + shortest(v[11]) + "}";
    if (v[12] != 0.0) {
        text += ", \"lead\": {\"stiffness\": " + shortest(v[12]) + ", \"alpha\": " +
                shortest(v[13]) + ", \"yield_displacement\": " + shortest(v[14]) +
                ", \"exponent\": " + shortest(v[15]) + ", \"beta\": " + shortest(v[16]) +
                ", \"gamma\": " + shortest(v[17]) + "}";
    }
    text += "}, \"flatValues\": [";
    for (int i = 0; i < LRB_PARAM_VALUES_LEN; i++) {
        text += (i == 0 ? "" : ", ") + shortest(v[i]);
    }
    return text + "]";
}

} // namespace

LeadRubberElement *find_element(int tag) {
    for (std::set<LeadRubberElement *>::iterator it = g_live.begin(); it != g_live.end();
         ++it) {
        if ((*it)->theTag == tag) {
            return *it;
        }
    }
    return NULL;
}

/* ------------------------------------------------- construction, identity -- */

LeadRubberElement::LeadRubberElement(int tag, int ndm, int nodeI, int nodeJ, lrb_element *lrb,
                                     double mass, bool doRayleigh,
                                     const BearingDescription &bearing)
    : Element(tag, kClassTag), lrb_(lrb), ndm_(ndm), ndf_(ndm == 2 ? 3 : 6),
      ndof_(2 * (ndm == 2 ? 3 : 6)), mass_(mass), doRayleigh_(doRayleigh), connected_(2),
      K_(NULL), K0_(NULL), M_(NULL), C0_(NULL), R_(NULL), RI_(NULL), load_(NULL),
      bearing_(bearing), committedTime_(0.0), held_(false), heldValid_(false),
      heldR_(ndof_), heldK_(ndof_ * ndof_), heldU_(ndof_) {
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

LeadRubberElement::~LeadRubberElement() {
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

const char *LeadRubberElement::getClassType() const {
    return ndm_ == 2 ? "LeadRubberMechanistic2d" : "LeadRubberMechanistic3d";
}
int LeadRubberElement::getNumExternalNodes() const { return 2; }
const ID &LeadRubberElement::getExternalNodes() { return connected_; }
Node **LeadRubberElement::getNodePtrs() { return theNodes_; }
int LeadRubberElement::getNumDOF() { return ndof_; }

void LeadRubberElement::setDomain(Domain *domain) {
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
    /* An element added part-way through an analysis starts its clock at the domain's
       time of that moment. */
    committedTime_ = domainTime();
}

/* ------------------------------------------------------------------ state -- */

double LeadRubberElement::domainTime() const {
    const double t = theDomain != NULL ? theDomain->getCurrentTime() : 0.0;
    return std::isfinite(t) ? t : 0.0;
}

/* The step's time increment (s) for liblrb's lead-core heating: the domain time now minus
   the domain time of the last commit. Every trial of a step (Newton iterations, a step
   cut and retried after revertToLastCommit) measures from the same committed time. If the
   time went backwards (loadConst -time 0.0 or setTime to an earlier time after gravity,
   reset, a static integrator whose pseudo-time is a falling load factor), dt is 0, an
   adiabatic step, and the next commit makes the current time the new reference
   (docs/opensees.md, "Time and lead-core heating"). */
int LeadRubberElement::update() {
    held_ = false;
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
    double dt = domainTime() - committedTime_;
    if (!(dt >= 0.0) || !std::isfinite(dt)) {
        dt = 0.0;
    }
    if (heldValid_ && dt == 0.0 && memcmp(ug, heldU_.data(), ndof_ * sizeof(double)) == 0) {
        /* A trial at the restored state itself (the host updates its domain after a
           restore): the restored state, with the force and tangent sent with it, as an
           uninterrupted run has them there. */
        if (lrb_element_revert_to_last_commit(lrb_) != LRB_OK) {
            return -1;
        }
        holdRestored();
        return 0;
    }
    g_state_determinations++;
    lrb_status rc;
    {
        ScopeTimer timer;
        rc = lrb_element_set_trial(lrb_, ug, (size_t)ndof_, dt, NULL);
    }
    if (rc != LRB_OK) {
        /* The handle keeps the previous trial and the committed state; OpenSees sees
           a failed update and cuts or reverts the step. */
        fail(format("update: %s", lrb_message().c_str()));
        return -1;
    }
    return 0;
}

int LeadRubberElement::commitState() {
    lrb_status rc = lrb_element_commit(lrb_);
    if (rc != LRB_OK) {
        fail(format("commitState: %s", lrb_message().c_str()));
        return -1;
    }
    /* The reference of the next step's dt (Domain::commit commits its elements at the
       step's time, before it records that time as its own committed time). */
    committedTime_ = domainTime();
    held_ = heldValid_ = false;
    /* The host's part: keeps the committed stiffness for Rayleigh beta_Kc. */
    return this->Element::commitState();
}

int LeadRubberElement::revertToLastCommit() {
    if (lrb_element_revert_to_last_commit(lrb_) != LRB_OK) {
        return -1;
    }
    holdRestored(); /* back to a restored state: its force and tangent again */
    return 0;
}

int LeadRubberElement::revertToStart() {
    if (lrb_element_revert_to_start(lrb_) != LRB_OK) {
        return -1;
    }
    /* Domain::revertToStart (ops.reset) reverts its elements, then sets its time to 0. */
    committedTime_ = 0.0;
    held_ = heldValid_ = false;
    return this->Element::revertToStart();
}

/* --------------------------------------- stiffness, mass, damping, forces -- */

const Matrix &LeadRubberElement::getTangentStiff() {
    if (held_) {
        return *K_;
    }
    ScopeTimer timer;
    lrb_element_tangent(lrb_, K_->data, (size_t)(ndof_ * ndof_));
    return *K_;
}

const Matrix &LeadRubberElement::getInitialStiff() { return *K0_; }

const Matrix &LeadRubberElement::getMass() { return *M_; }

const Matrix &LeadRubberElement::getDamp() {
    /* Rayleigh damping only when asked for (-doRayleigh of the built-in bearings). */
    if (doRayleigh_) {
        return this->Element::getDamp();
    }
    return *C0_;
}

const Vector &LeadRubberElement::getResistingForce() {
    if (held_) {
        return *R_;
    }
    ScopeTimer timer;
    lrb_element_resisting_force(lrb_, R_->theData, (size_t)ndof_);
    return *R_;
}

const Vector &LeadRubberElement::getResistingForceIncInertia() {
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

void LeadRubberElement::zeroLoad() {
    for (int i = 0; i < ndof_; i++) {
        load_->theData[i] = 0.0;
    }
}

int LeadRubberElement::addLoad(ElementalLoad *, double) {
    fail("addLoad: element loads are not supported (apply nodal loads)");
    return -1;
}

int LeadRubberElement::addInertiaLoadToUnbalance(const Vector &accel) {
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

/* -------------------------------------------------------------- responses -- */

Response *LeadRubberElement::setResponse(const char **argv, int argc, OPS_Stream &) {
    if (argc < 1 || argv == NULL || argv[0] == NULL) {
        return NULL;
    }
    int id = lrb_response_id(argv[0]);
    size_t n = 0;
    if (id < 0 || lrb_element_response_len(lrb_, id, &n) != LRB_OK || n == 0) {
        return NULL;
    }
    if (out_.size() < n) {
        out_.resize(n); /* the lengths are fixed per element: getResponse never resizes */
    }
    Vector shape((int)n);
    void *mem = ::operator new(kResponseAlloc);
    memset(mem, 0, kResponseAlloc);
    ElementResponse *r = new (mem) ElementResponse(this, id, shape);
    return reinterpret_cast<Response *>(r);
}

int LeadRubberElement::getResponse(int id, Information &info) {
    size_t written = 0;
    if (lrb_element_response(lrb_, id, out_.data(), out_.size(), &written) != LRB_OK) {
        fail(format("getResponse: %s", lrb_message().c_str()));
        return -1;
    }
    Vector v(out_.data(), (int)written);
    return info.setVector(v);
}

/* --------------------------------------------------- the rest of the interface -- */

void LeadRubberElement::Print(OPS_Stream &s, int flag) {
    stream_puts(s, (flag == LRBOS_HOST_PRINT_JSON ? printJson() : printText()).c_str());
}

/* Print's JSON object for printModel('-JSON'): the element, its geometry, and the
   bearing's parameters in the parameter schema (a valid `params` mapping for
   lead_rubber_element) and as flat values, all in the shortest round-trip form. */
std::string LeadRubberElement::printJson() {
    std::string text = format("\t\t\t{\"name\": %d, \"type\": \"%s\", \"nodes\": [%d, %d], "
                              "\"mass\": %s, \"doRayleigh\": %d",
                              this->theTag, getClassType(), connected_.data[0],
                              connected_.data[1], shortest(mass_).c_str(), doRayleigh_ ? 1 : 0);
    if (bearing_.known) {
        text += geometry_json(bearing_, ndm_) + parameters_json(bearing_);
    }
    return text + "}";
}

/* Print's text: the element, its geometry, the bearing's parameters (by their names in
   the parameter schema, and as the flat values that make the same bearing), the derived
   quantities and the current resisting force. */
std::string LeadRubberElement::printText() {
    std::string text = format("Element: %d type: %s iNode: %d jNode: %d mass: %g "
                              "doRayleigh: %d\n",
                              this->theTag, getClassType(), connected_.data[0],
                              connected_.data[1], mass_, doRayleigh_ ? 1 : 0);
    if (bearing_.known) {
        text += geometry_text(bearing_, ndm_);
        text += parameters_text(bearing_);
    }
    double f[12];
    if (lrb_element_resisting_force(lrb_, f, (size_t)ndof_) == LRB_OK) {
        text += "  resisting force:";
        for (int i = 0; i < ndof_; i++) {
            text += format(" %.6g", f[i]);
        }
        text += "\n";
    }
    return text;
}

int LeadRubberElement::displaySelf(Renderer &, int, float, const char **, int) { return 0; }

/* What sendSelf sends, under the element's database tag and the commit tag: one ID, a
   header (kSendVersion, ndm, node I, node J, record length, doRayleigh, whether the
   current trial is the committed state) and then the doubles, each as its two 32-bit
   halves (bit for bit): the bearing's flat parameter values (lrb_params_to_values order),
   the geometry and mass (shearDist, rotStiffness, torStiffness, mass), the domain time of
   the last commit, the committed record (lrb_element_committed_state), and the current
   resisting force and tangent. The last two matter because a restart re-solves forces and
   tangent at the committed deformation with a zero increment: the trials that follow are
   those of an uninterrupted run, but the tangent at the committed state itself is the
   neutral branch's (the lead core elastic), not that of the step that led there, and the
   host's first Newton iteration would start from it. So recvSelf holds the sent force
   and tangent until the next update() (and again after a revertToLastCommit to the
   restored state), when the trial was the committed state at the save. An ID rather than a Vector because the FileDatastore
   of the openseespy wheels faults reading back any Vector of more than 24 entries (its
   vectorised copy loads from a buffer 4 bytes off alignment, docs/opensees.md). recvSelf
   accepts only what this very element sent: the same kind, nodes, record length,
   parameters, geometry and mass (bit for bit), then imports the record
   (lrb_element_set_committed_state, validated) -- docs/opensees.md, "Database, save and
   restore". */
namespace {
const int kSendVersion = 1;
const int kSendHeader = 7;
const int kSendScalars = LRB_PARAM_VALUES_LEN + 5;

void put_double(int *to, double x) { memcpy(to, &x, sizeof x); }
double get_double(const int *from) {
    double x;
    memcpy(&x, from, sizeof x);
    return x;
}
} // namespace

/* The message sendSelf sends (the ID's entries; see above), or false with the reason. */
bool LeadRubberElement::sendMessage(std::vector<int> *out, std::string *why) const {
    if (!bearing_.known) {
        *why = "the element's parameters are unknown";
        return false;
    }
    const size_t n = lrb_element_state_len(lrb_), nk = (size_t)(ndof_ * ndof_);
    std::vector<double> v(kSendScalars + n + ndof_ + nk), trial(n);
    memcpy(v.data(), bearing_.values, sizeof bearing_.values);
    v[LRB_PARAM_VALUES_LEN + 0] = bearing_.shear_dist;
    v[LRB_PARAM_VALUES_LEN + 1] = bearing_.rot_stiffness;
    v[LRB_PARAM_VALUES_LEN + 2] = bearing_.tor_stiffness;
    v[LRB_PARAM_VALUES_LEN + 3] = mass_;
    v[LRB_PARAM_VALUES_LEN + 4] = committedTime_;
    double *const record = v.data() + kSendScalars;
    size_t written = 0;
    if (lrb_element_committed_state(lrb_, record, n) != LRB_OK ||
        lrb_element_response(lrb_, LRB_RESPONSE_STATE, trial.data(), n, &written) != LRB_OK ||
        lrb_element_resisting_force(lrb_, record + n, (size_t)ndof_) != LRB_OK ||
        lrb_element_tangent(lrb_, record + n + ndof_, nk) != LRB_OK) {
        *why = lrb_message();
        return false;
    }
    const bool current = written == n && memcmp(trial.data(), record, n * sizeof(double)) == 0;
    const int head[kSendHeader] = {kSendVersion,       ndm_,   connected_.data[0],
                                   connected_.data[1], (int)n, doRayleigh_ ? 1 : 0,
                                   current ? 1 : 0};
    out->assign(head, head + kSendHeader);
    out->resize(kSendHeader + 2 * v.size());
    for (size_t i = 0; i < v.size(); i++) {
        put_double(out->data() + kSendHeader + 2 * i, v[i]);
    }
    return true;
}

int LeadRubberElement::sendSelf(int commitTag, Channel &channel) {
    std::vector<int> msg;
    std::string why;
    if (!sendMessage(&msg, &why)) {
        fail("sendSelf: " + why);
        return -1;
    }
    ID id((int)msg.size());
    memcpy(id.data, msg.data(), msg.size() * sizeof(int));
    if (channel_send_id(channel, this->getDbTag(), commitTag, id, &why) < 0) {
        fail("sendSelf: the channel failed to send" + (why.empty() ? "" : ": " + why));
        return -1;
    }
    return 0;
}

int LeadRubberElement::recvSelf(int commitTag, Channel &channel, FEM_ObjectBroker &) {
    std::vector<int> own;
    std::string why;
    if (!sendMessage(&own, &why)) {
        fail("recvSelf: " + why);
        return -1;
    }
    /* what this element sends has the length of what it can receive */
    ID id((int)own.size());
    if (channel_recv_id(channel, this->getDbTag(), commitTag, id, &why) < 0) {
        fail(format("recvSelf: the channel has no record of %zu entries for this element "
                    "(database tag %d, commit tag %d)%s",
                    own.size(), this->getDbTag(), commitTag,
                    why.empty() ? "" : (": " + why).c_str()));
        return -1;
    }
    const int *got = id.data;
    if (memcmp(got, own.data(), (kSendHeader - 1) * sizeof(int)) != 0) {
        fail(format("recvSelf: received (version %d, ndm %d, nodes %d %d, record length %d, "
                    "doRayleigh %d), this element is (%d, %d, %d %d, %d, %d)",
                    got[0], got[1], got[2], got[3], got[4], got[5], own[0], own[1], own[2],
                    own[3], own[4], own[5]));
        return -1;
    }
    /* the parameters, geometry and mass must be this element's, bit for bit (the domain
       time of the commit, value kSendScalars - 1, is the received one) */
    for (int i = 0; i < kSendScalars - 1; i++) {
        const int k = kSendHeader + 2 * i;
        if (memcmp(got + k, own.data() + k, 2 * sizeof(int)) != 0) {
            fail(format("recvSelf: received value %d (%s) = %.17g, this element has %.17g", i,
                        i < LRB_PARAM_VALUES_LEN ? "a flat parameter value" : "geometry or mass",
                        get_double(got + k), get_double(own.data() + k)));
            return -1;
        }
    }
    const size_t n = (size_t)own[4];
    std::vector<double> record(n);
    for (size_t i = 0; i < n; i++) {
        record[i] = get_double(got + kSendHeader + 2 * (kSendScalars + i));
    }
    if (lrb_element_set_committed_state(lrb_, record.data(), n) != LRB_OK) {
        fail(format("recvSelf: %s", lrb_message().c_str()));
        return -1;
    }
    committedTime_ = get_double(got + kSendHeader + 2 * (kSendScalars - 1));
    lrb_element_tangent(lrb_, K_->data, (size_t)(ndof_ * ndof_));
    lrb_element_resisting_force(lrb_, R_->theData, (size_t)ndof_);
    heldValid_ = got[kSendHeader - 1] == 1;
    if (heldValid_) {
        /* the committed nodal displacements: the record's last entries */
        memcpy(heldU_.data(), record.data() + n - ndof_, ndof_ * sizeof(double));
        const int *at = got + kSendHeader + 2 * (kSendScalars + n);
        for (int i = 0; i < ndof_; i++) {
            heldR_[i] = get_double(at + 2 * i);
        }
        for (int i = 0; i < ndof_ * ndof_; i++) {
            heldK_[i] = get_double(at + 2 * (ndof_ + i));
        }
    }
    holdRestored();
    return 0;
}

/* The force and tangent sent with the restored state, into R_ and K_, held until the
   next update (see sendMessage); nothing without them. */
void LeadRubberElement::holdRestored() {
    held_ = heldValid_;
    if (held_) {
        memcpy(R_->theData, heldR_.data(), heldR_.size() * sizeof(double));
        memcpy(K_->data, heldK_.data(), heldK_.size() * sizeof(double));
    }
}

#ifdef LRBOS_TEST_EXTRA_VIRTUAL
int LeadRubberElement::lrbosTestExtraSlot() { return 0; }
#endif

void LeadRubberElement::fail(const std::string &msg) {
    lastError_ = msg;
    if (g_warnings) {
        fprintf(stderr, "WARNING lead_rubber_element %d: %s\n", this->theTag, msg.c_str());
    }
}

} // namespace lrbos
