/*
 * ops_min_abi.h -- our own minimal declarations of the binary interface of the OpenSees
 * library inside the openseespy wheels (openseespylinux/opensees.so), layout by layout.
 *
 * Written for this project from what the wheels themselves expose: their exported symbol
 * names, the slot order of their vtables (ffi/opensees/tools/dump_vtable.py prints them)
 * and the class sizes and member offsets in their debug information. It contains no
 * OpenSees source or header text.
 *
 * Layouts. The shim is compiled once per binary layout listed in
 * lead_rubber_opensees/_layouts.py (LAYOUTS), with -DLRBOS_LAYOUT=<its id>; the loader
 * picks the build for the installed openseespylinux release (RELEASES). This header
 * declares layout 1 ("v1": every openseespylinux release from 3.5.1.12 to 3.7.1.2 has
 * it, the dumps of their Element vtables are identical). A release with another layout
 * adds its differences here under `#if LRBOS_LAYOUT == <new id>` and a LAYOUTS entry.
 * Whatever the table says, the shim's runtime guard (abi_guard.cpp, lrbos_abi_check)
 * compares every slot and offset used here with the loaded host and refuses to run on
 * any difference.
 *
 * Conventions:
 *  - The polymorphic bases of our element (TaggedObject, MovableObject, DomainComponent,
 *    Element) are declared with the host's virtual functions in the host's slot order and
 *    the host's data members, so that our derived class has the host's vtable layout.
 *  - Every other host class (Node, Domain, Information, OPS_Stream, ...) is opaque: the
 *    methods we call are declared NON-virtual, so calls bind to the exported symbol of the
 *    base implementation and never go through a host vtable (symbols do not move between
 *    releases; vtable slots do). This is valid for the plain Node, Domain and Information
 *    objects openseespy uses; the shim checks the dynamic type (typeinfo) before relying on
 *    it. The one virtual call into a host object (OPS_Stream::operator<< for Print) goes
 *    through a slot that is discovered at run time from the host's own vtable.
 *  - Vector, Matrix and ID have no vtable: they are declared with their data layout and the
 *    host's constructors and destructors.
 */
#ifndef LRB_OPS_MIN_ABI_H
#define LRB_OPS_MIN_ABI_H

#include <cstddef>

#ifndef LRBOS_LAYOUT
#error "compile with -DLRBOS_LAYOUT=<id> of a layout in lead_rubber_opensees/_layouts.py"
#endif
#if LRBOS_LAYOUT != 1
#error "unknown LRBOS_LAYOUT: ops_min_abi.h declares layout 1 (v1) only"
#endif

class Channel;
class FEM_ObjectBroker;
class Renderer;
class ElementalLoad;
class Damping;
class Parameter;
class Response;
class Domain;
class Node;
class Information;
class OPS_Stream;
class Element;
class Matrix;

/* ------------------------------------------------------------ plain classes -- */

/* Dense vector: 24 bytes. */
class Vector {
  public:
    explicit Vector(int size);        /* zero-filled, owns its data */
    Vector(double *data, int size);   /* wraps `data`, does not own it */
    ~Vector();
    /* this = thisFact * this + otherFact * m * v (used by the guard to confirm the
       column-major storage of Matrix) */
    int addMatrixVector(double thisFact, const Matrix &m, const Vector &v, double otherFact);
    int sz;
    double *theData;
    int fromFree;

  private:
    Vector(const Vector &);
    Vector &operator=(const Vector &);
};

/* Dense matrix, column-major storage (entry (i, j) at data[i + numRows * j]): 32 bytes. */
class Matrix {
  public:
    Matrix(int rows, int cols);       /* zero-filled, owns its data */
    ~Matrix();
    int numRows;
    int numCols;
    int dataSize;
    double *data;
    int fromFree;

  private:
    Matrix(const Matrix &);
    Matrix &operator=(const Matrix &);
};

/* Integer vector: 24 bytes. */
class ID {
  public:
    explicit ID(int size);
    ~ID();
    int sz;
    int *data;
    int arraySize;
    int fromFree;

  private:
    ID(const ID &);
    ID &operator=(const ID &);
};

/* ------------------------------------------------------------ opaque classes -- */

class Node {
  public:
    int getNumberDOF() const;
    const Vector &getCrds() const;
    const Vector &getTrialDisp();
    const Vector &getTrialVel();
    const Vector &getTrialAccel();
    const Vector &getRV(const Vector &accel);

  private:
    Node();
};

class Domain {
  public:
    Node *getNode(int tag);
    Element *getElement(int tag);
    bool addElement(Element *element);
    /* The domain's (pseudo-)time: the analysis time of a transient analysis, the load
       factor lambda of a static one. Virtual in the host, slot 43 of Domain's vtable in
       layout v1 (LRBOS_HOST_DOMAIN_SLOT_CURRENT_TIME); called here by its exported symbol
       _ZNK6Domain14getCurrentTimeEv like the other Domain methods, and the guard checks
       that the interpreter's domain has exactly that function in that slot. */
    double getCurrentTime() const;

  private:
    Domain();
};

class Information {
  public:
    int setVector(const Vector &v);

  private:
    Information();
};

/* The host's response object for element responses (80 bytes in the host; element.cpp
   allocates it with room to spare and checks the extent at load time). */
class ElementResponse {
  public:
    ElementResponse(Element *element, int id, const Vector &size_template);
    ~ElementResponse();
    unsigned char opaque_[80];
};

/* The domain of the interpreter (OPS_GetDomain in the Tcl and Python interpreters). */
Domain *ops_getdomain_();

/* ------------------------------------------------- polymorphic base classes -- */

class TaggedObject {
  public:
    explicit TaggedObject(int tag);
    virtual ~TaggedObject();                             /* slots 0, 1 */
    virtual void Print(OPS_Stream &s, int flag) = 0;     /* slot 2 */
    int theTag;
};

class MovableObject {
  public:
    MovableObject(int classTag, int dbTag);
    virtual ~MovableObject();                                            /* 0, 1 */
    virtual const char *getClassType() const;                            /* 2 */
    virtual int sendSelf(int commitTag, Channel &channel) = 0;           /* 3 */
    virtual int recvSelf(int commitTag, Channel &channel,
                         FEM_ObjectBroker &broker) = 0;                  /* 4 */
    virtual int setParameter(const char **argv, int argc, Parameter &p); /* 5 */
    virtual int updateParameter(int id, Information &info);              /* 6 */
    virtual int activateParameter(int id);                               /* 7 */
    virtual int setVariable(const char *variable, Information &info);    /* 8 */
    virtual int getVariable(const char *variable, Information &info);    /* 9 */
    int getClassTag() const;                                             /* exported */
    int getDbTag() const;                                                /* exported */
    int classTag;
    int dbTag;
};

class DomainComponent : public TaggedObject, public MovableObject {
  public:
    virtual ~DomainComponent();
    virtual void setDomain(Domain *domain);                              /* 3 */
    virtual Domain *getDomain() const;                                   /* 4 */
    virtual int displaySelf(Renderer &r, int mode, float fact, const char **modes,
                            int num);                                    /* 5 */
    Domain *theDomain;

  protected:
    DomainComponent(int tag, int classTag);
};

class Element : public DomainComponent {
  public:
    Element(int tag, int classTag);
    virtual ~Element();
    virtual int displaySelf(Renderer &r, int mode, float fact, const char **modes,
                            int num);                                    /* 5 */
    virtual int getNumExternalNodes() const = 0;                         /* 6 */
    virtual const ID &getExternalNodes() = 0;                            /* 7 */
    virtual Node **getNodePtrs() = 0;                                    /* 8 */
    virtual int getNumDOF() = 0;                                         /* 9 */
    virtual double getCharacteristicLength();                            /* 10 */
    virtual int commitState();                                           /* 11 */
    virtual int revertToLastCommit() = 0;                                /* 12 */
    virtual int revertToStart();                                         /* 13 */
    virtual int update();                                                /* 14 */
#ifdef LRBOS_TEST_EXTRA_VIRTUAL
    /* TEST ONLY: one virtual more than the host has, as a stale or foreign header would
       declare; every later slot moves by one. The ABI guard must refuse this build. */
    virtual int lrbosTestExtraSlot() = 0;
#endif
    virtual bool isSubdomain();                                          /* 15 */
    virtual const Matrix &getTangentStiff() = 0;                         /* 16 */
    virtual const Matrix &getInitialStiff() = 0;                         /* 17 */
    virtual const Matrix &getDamp();                                     /* 18 */
    virtual const Matrix &getMass();                                     /* 19 */
    virtual const Matrix &getGeometricTangentStiff();                    /* 20 */
    virtual void zeroLoad();                                             /* 21 */
    virtual int addLoad(ElementalLoad *load, double factor);             /* 22 */
    virtual int addLoad(ElementalLoad *load, const Vector &factors);     /* 23 */
    virtual int addInertiaLoadToUnbalance(const Vector &accel);          /* 24 */
    virtual int setRayleighDampingFactors(double alphaM, double betaK, double betaK0,
                                          double betaKc);                /* 25 */
    virtual int setDamping(Domain *domain, Damping *damping);            /* 26 */
    virtual const Vector &getResistingForce() = 0;                       /* 27 */
    virtual const Vector &getResistingForceIncInertia();                 /* 28 */
    virtual Response *setResponse(const char **argv, int argc,
                                  OPS_Stream &output);                   /* 29 */
    virtual int getResponse(int id, Information &info);                  /* 30 */
    virtual int getResponseSensitivity(int id, int gradIndex, Information &info); /* 31 */
    virtual int addInertiaLoadSensitivityToUnbalance(const Vector &accel,
                                                     bool tag);          /* 32 */
    virtual const Vector &getResistingForceSensitivity(int gradIndex);   /* 33 */
    virtual const Matrix &getTangentStiffSensitivity(int gradIndex);     /* 34 */
    virtual const Matrix &getInitialStiffSensitivity(int gradIndex);     /* 35 */
    virtual const Matrix &getCommittedStiffSensitivity(int gradIndex);   /* 36 */
    virtual const Matrix &getDampSensitivity(int gradIndex);             /* 37 */
    virtual const Matrix &getMassSensitivity(int gradIndex);             /* 38 */
    virtual int commitSensitivity(int gradIndex, int numGrads);          /* 39 */
    virtual int addResistingForceToNodalReaction(int flag);              /* 40 */
    virtual int storePreviousK(int numK);                                /* 41 */
    virtual const Matrix *getPreviousK(int num);                         /* 42 */
    virtual void onActivate();                                           /* 43 */
    virtual void onDeactivate();                                         /* 44 */
    bool isActive();                                                     /* exported */

    double alphaM;
    double betaK;
    double betaK0;
    double betaKc;
    Matrix *Kc;
    Matrix **previousK;
    int numPreviousK;
    int index;
    int nodeIndex;
    bool is_this_element_active;

  protected:
    const Vector &getRayleighDampingForces();                            /* exported */
};

/* What the declarations above assume about the host (checked again at run time). */
#define LRBOS_HOST_ELEMENT_SLOTS 45
#define LRBOS_HOST_MOVABLE_SLOTS 10
#define LRBOS_HOST_SIZEOF_ELEMENT 104
#define LRBOS_HOST_SIZEOF_ELEMENT_RESPONSE 80
#define LRBOS_HOST_OFFSET_MOVABLE 16
/* Slot of Domain::getCurrentTime() const in the host's Domain vtable (slot 0 = the first
   virtual function: the two destructor entries are 0 and 1, then Domain's virtuals in
   declaration order, the overloads of addSP_Constraint and removeSP_Constraint each in
   their own place). The shim calls the function by symbol; the guard checks the slot. */
#define LRBOS_HOST_DOMAIN_SLOT_CURRENT_TIME 43
/* The `flag` printModel('-JSON') passes to Print: the element then writes one JSON object
   (the Domain writes the separators between elements). Any other flag: plain text. */
#define LRBOS_HOST_PRINT_JSON 25000

#endif /* LRB_OPS_MIN_ABI_H */
