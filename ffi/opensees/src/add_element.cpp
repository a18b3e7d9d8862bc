/*
 * add_element.cpp -- lrbos_add_element's work: from an lrbos_element_spec (filled by the
 * Python loader, or parsed from a command line) to a LeadRubberElement in the interpreter's
 * domain. In order: the guard and the domain, the model dimension, the two nodes, the
 * bearing parameters, the liblrb element (2-D or 3-D geometry), and the domain's
 * addElement (make_element stops before it: the Tcl interpreter adds the element itself). Every step returns 0 or an
 * LRBOS_ERR_* code with a message naming the problem; nothing is added on an error.
 */
#include "shim_internal.h"

#include <cmath>

namespace lrbos {
namespace {

/* Coordinates of the two nodes, padded with zeros to three. */
struct NodeCoords {
    double x[2][3];
};

/* The guard has passed, the spec is there with a valid ndm, and the interpreter's domain
   is a plain Domain. */
int check_preconditions(const lrbos_element_spec *s, Domain **domain, std::string *err) {
    if (!g_guard_passed) {
        *err = "the OpenSees ABI guard has not passed (lrbos_abi_check): refusing to add "
               "elements";
        return LRBOS_ERR_GUARD;
    }
    if (s == NULL || (s->ndm != 0 && s->ndm != 2 && s->ndm != 3)) {
        *err = "ndm must be 2, 3 or 0 (from the nodes)";
        return LRBOS_ERR_MODEL;
    }
    Domain *d = ops_getdomain_();
    if (d == NULL || typeinfo_of(d) != host_sym("_ZTI6Domain")) {
        *err = "the interpreter's domain is not available";
        return LRBOS_ERR_HOST;
    }
    *domain = d;
    return 0;
}

/* The model dimension: the spec's, or (ndm 0) node I's number of coordinates. A missing
   node I gives 2 here and is reported by collect_nodes. */
int resolve_ndm(Domain *d, const lrbos_element_spec &s, int *ndm, std::string *err) {
    if (s.ndm != 0) {
        *ndm = s.ndm;
        return 0;
    }
    Node *n = d->getNode(s.node_i);
    int found = n != NULL && typeinfo_of(n) == host_sym("_ZTI4Node") ? n->getCrds().sz : 0;
    if (n != NULL && found != 2 && found != 3) {
        *err = format("node %d has %d coordinates; the element needs a 2-D or a 3-D model",
                      s.node_i, found);
        return LRBOS_ERR_MODEL;
    }
    *ndm = found == 0 ? 2 : found;
    return 0;
}

/* The tag is free and both nodes exist, are plain Nodes and have ndm coordinates and the
   element's DOFs; their coordinates go to `c`. */
int collect_nodes(Domain *d, const lrbos_element_spec &s, int ndm, NodeCoords *c,
                  std::string *err) {
    const int ndf = ndm == 2 ? 3 : 6;
    if (d->getElement(s.tag) != NULL) {
        *err = format("element %d already exists", s.tag);
        return LRBOS_ERR_MODEL;
    }
    const int tags[2] = {s.node_i, s.node_j};
    for (int i = 0; i < 2; i++) {
        Node *node = d->getNode(tags[i]);
        if (node == NULL) {
            *err = format("node %d does not exist (define both nodes before the element)",
                          tags[i]);
            return LRBOS_ERR_MODEL;
        }
        if (typeinfo_of(node) != host_sym("_ZTI4Node")) {
            *err = format("node %d is not a plain Node", tags[i]);
            return LRBOS_ERR_HOST;
        }
        const Vector &crd = node->getCrds();
        if (crd.sz != ndm || node->getNumberDOF() != ndf) {
            *err = format("node %d has %d coordinates and %d DOFs; the %d-D element needs %d "
                          "and %d (model('basic', '-ndm', %d, '-ndf', %d))",
                          tags[i], crd.sz, node->getNumberDOF(), ndm, ndm, ndf, ndm, ndf);
            return LRBOS_ERR_MODEL;
        }
        for (int k = 0; k < 3; k++) {
            c->x[i][k] = k < ndm ? crd.theData[k] : 0.0;
        }
    }
    return 0;
}

/* Converts `*p` into the host model's units `s.units` (none given: kept as they are);
   on an error `*p` is freed. */
int to_host_units(const lrbos_element_spec &s, lrb_params **p, std::string *err) {
    if (s.units == NULL || s.units[0] == 0) {
        return 0;
    }
    lrb_params *q = NULL;
    const lrb_status rc = lrb_params_to_units(*p, s.units, &q);
    lrb_params_free(*p);
    *p = q;
    if (rc != LRB_OK) {
        *err = lrb_message();
        return LRBOS_ERR_PARAMS;
    }
    return 0;
}

/* The bearing parameters from the spec's source (preset, TOML, JSON or flat values), in
   the host model's units. */
int make_params(const lrbos_element_spec &s, lrb_params **p, std::string *err) {
    lrb_status rc;
    switch (s.params_kind) {
    case 0: {
        std::string name(s.text != NULL ? s.text : "", s.text != NULL ? s.text_len : 0);
        rc = lrb_params_preset(name.c_str(), p);
        break;
    }
    case 1:
        rc = lrb_params_from_toml(s.text, s.text_len, p);
        break;
    case 2:
        rc = lrb_params_from_json(s.text, s.text_len, p);
        break;
    case 3:
        rc = lrb_params_from_values(s.values, s.n_values, p);
        break;
    default:
        *err = "unknown parameter source";
        return LRBOS_ERR_PARAMS;
    }
    if (rc != LRB_OK) {
        *err = lrb_message();
        return LRBOS_ERR_PARAMS;
    }
    return to_host_units(s, p, err);
}

/* The liblrb element of parameters `p` between the nodes at `c`, with the spec's
   orientation, shear distance and springs (liblrb checks them). */
int make_lrb_element(const lrbos_element_spec &s, int ndm, const lrb_params *p,
                     const NodeCoords &c, lrb_element **e, std::string *err) {
    lrb_status rc;
    if (ndm == 2) {
        lrb_geometry2d g;
        for (int k = 0; k < 2; k++) {
            g.node_i[k] = c.x[0][k];
            g.node_j[k] = c.x[1][k];
            g.orientation[k] = s.has_orient_x ? s.orient_x[k] : 0.0;
        }
        g.shear_distance = s.shear_dist;
        g.rotational_stiffness = s.rot_stiffness;
        rc = lrb_element_new_2d(p, &g, e);
    } else {
        lrb_geometry3d g;
        for (int k = 0; k < 3; k++) {
            g.node_i[k] = c.x[0][k];
            g.node_j[k] = c.x[1][k];
            g.orientation[k] = s.has_orient_x ? s.orient_x[k] : 0.0;
            g.local_y[k] = s.has_orient_y ? s.orient_y[k] : 0.0;
        }
        g.shear_distance = s.shear_dist;
        g.rotational_stiffness = s.rot_stiffness;
        g.torsional_stiffness = s.tor_stiffness;
        rc = lrb_element_new_3d(p, &g, e);
    }
    if (rc != LRB_OK) {
        *err = lrb_message();
        return LRBOS_ERR_GEOMETRY;
    }
    return 0;
}

/* What Print shows of the bearing: the parameters of `p` and the spec's geometry. */
BearingDescription describe_bearing(const lrbos_element_spec &s, const lrb_params *p) {
    BearingDescription b;
    b.known = lrb_params_to_values(p, b.values, LRB_PARAM_VALUES_LEN) == LRB_OK &&
              lrb_params_info(p, &b.info) == LRB_OK;
    b.shear_dist = s.shear_dist;
    b.rot_stiffness = s.rot_stiffness;
    b.tor_stiffness = s.tor_stiffness;
    b.units = NULL;
    b.known = b.known && lrb_params_units(p, &b.units) == LRB_OK;
    return b;
}

} // namespace

int add_element(const lrbos_element_spec *spec, std::string *err) {
    LeadRubberElement *ele = NULL;
    int rc = make_element(spec, &ele, err);
    if (rc != 0) {
        return rc;
    }
    if (!ops_getdomain_()->addElement(ele)) {
        const int tag = spec->tag;
        delete ele;
        *err = format("the domain refused element %d", tag);
        return LRBOS_ERR_HOST;
    }
    return 0;
}

int make_element(const lrbos_element_spec *spec, LeadRubberElement **out, std::string *err) {
    *out = NULL;
    Domain *d = NULL;
    int rc = check_preconditions(spec, &d, err);
    if (rc != 0) {
        return rc;
    }
    const lrbos_element_spec &s = *spec;
    int ndm = 0;
    if ((rc = resolve_ndm(d, s, &ndm, err)) != 0) {
        return rc;
    }
    NodeCoords coords;
    if ((rc = collect_nodes(d, s, ndm, &coords, err)) != 0) {
        return rc;
    }
    lrb_params *p = NULL;
    if ((rc = make_params(s, &p, err)) != 0) {
        return rc;
    }
    if (!(s.mass >= 0.0) || !std::isfinite(s.mass)) {
        lrb_params_free(p);
        *err = format("mass = %g must be finite and >= 0", s.mass);
        return LRBOS_ERR_GEOMETRY;
    }
    lrb_element *e = NULL;
    rc = make_lrb_element(s, ndm, p, coords, &e, err);
    const BearingDescription bearing = describe_bearing(s, p);
    lrb_params_free(p); /* the element keeps its own reference */
    if (rc != 0) {
        return rc;
    }
    /* `e` is owned by the element from here on. */
    *out = new LeadRubberElement(s.tag, ndm, s.node_i, s.node_j, e, s.mass, s.do_rayleigh != 0,
                                 bearing);
    return 0;
}

} // namespace lrbos
