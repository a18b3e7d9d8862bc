/*
 * api.cpp -- the exported C API of the shim: the lrbos_* functions that the Python package
 * lead_rubber_opensees binds with ctypes (_loader._bind). They are the only symbols the
 * shim exports (everything else is built with -fvisibility=hidden).
 */
#include "shim_internal.h"

using namespace lrbos;

/* The binary layout this build declares (LRBOS_LAYOUT: the `id` of a layout in
   lead_rubber_opensees/_layouts.py). The loader checks it is the layout it chose. */
LRBOS_EXPORT int lrbos_layout(void) { return LRBOS_LAYOUT; }

/* Path of the host library this shim is bound to (the object defining ops_getdomain_), or
   "" if unknown. The loader compares it with openseespylinux.opensees.__file__. */
LRBOS_EXPORT const char *lrbos_host_path(void) { return host_path().c_str(); }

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
    std::string text;
    int mismatches = run_abi_guard(verbose != 0, shift, &text);
    copy_out(text, report, report_len);
    return mismatches;
}

/* Makes one element and adds it to the interpreter's domain. Returns 0, or one of the
   LRBOS_ERR_* codes with a message in `err`. */
LRBOS_EXPORT int lrbos_add_element(const lrbos_element_spec *s, char *err, size_t err_len) {
    std::string msg;
    int rc = add_element(s, &msg);
    if (rc != 0) {
        copy_out(msg, err, err_len);
    }
    return rc;
}

/* The same element from its command-line words (element_args.cpp): `argv` = $tag $iNode
   $jNode <parameters> <options>, as Tcl's `element LeadRubber ...` passes them to
   OPS_LeadRubber. Parses, makes and adds the element; 0 or an LRBOS_ERR_* code. (Python
   uses it to test the Tcl syntax in openseespy.) */
LRBOS_EXPORT int lrbos_add_element_args(int argc, const char *const *argv, char *err,
                                        size_t err_len) {
    std::string msg;
    ParsedElement parsed;
    int rc = g_guard_passed ? parse_element_args(argc, argv, &parsed, &msg) : 0;
    if (rc == 0) {
        rc = add_element(&parsed.spec, &msg);
    }
    if (rc != 0) {
        copy_out(msg, err, err_len);
    }
    return rc;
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
