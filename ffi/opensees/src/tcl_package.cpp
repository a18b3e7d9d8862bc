/*
 * tcl_package.cpp -- the element as a Tcl OpenSees package: LeadRubber.so, exporting
 * OPS_LeadRubber (built by build_backend/lrbos_backend.py from the shim's sources plus this
 * file; not part of the Python shim).
 *
 * Tcl OpenSees resolves an element type it does not know through its package loader
 * (getLibraryFunction, SRC/api/packages.cpp): `element LeadRubber ...` makes it
 * dlopen("LeadRubber.so") -- searched on LD_LIBRARY_PATH and the system paths -- and call
 * OPS_LeadRubber() with the words after the type as its current input (read with
 * OPS_GetNumRemainingInputArgs and OPS_GetString, C functions of the host's elementAPI);
 * the Element returned is added to the interpreter's domain by the interpreter, a NULL
 * makes the command fail.
 *
 * The library leaves the host's symbols undefined: they are resolved when it is loaded,
 * from the OpenSees executable (which exports them when linked with -rdynamic, as the
 * OpenSees Makefiles do) or from the library that defines the interpreter. Nothing runs on
 * a host before the ABI guard has passed on it: the first call runs the guard and refuses
 * (every call, with the report once) on any difference from the layout it was built for.
 */
#include "shim_internal.h"

#include <cstdio>
#include <vector>

/* The host's elementAPI (C linkage; OPS_GetString is the macro name of ops_getstring). */
extern "C" int OPS_GetNumRemainingInputArgs();
extern "C" const char *ops_getstring();

using namespace lrbos;

namespace {

/* Runs the guard once per process; false (and the report on stderr, once) if it refused. */
bool guard_once() {
    static int state = 0; /* 0 not run, 1 passed, -1 refused */
    if (state == 0) {
        std::string report;
        int mismatches = run_abi_guard(false, 0, &report);
        state = mismatches == 0 && g_guard_passed ? 1 : -1;
        if (state < 0) {
            fprintf(stderr,
                    "WARNING element LeadRubber: this OpenSees does not have the binary layout "
                    "LeadRubber.so was built for (layout %d); refusing to run, as the element's "
                    "forces would be silently wrong.\n%s",
                    LRBOS_LAYOUT, report.c_str());
        }
    }
    return state > 0;
}

} // namespace

/* Called by Tcl OpenSees for `element LeadRubber $tag $iNode $jNode ...`
   (element_args.cpp has the syntax). Returns the new element, or NULL after a message. */
LRBOS_EXPORT void *OPS_LeadRubber() {
    if (!guard_once()) {
        fprintf(stderr, "WARNING element LeadRubber: refused (ABI guard, see above)\n");
        return NULL;
    }
    const int n = OPS_GetNumRemainingInputArgs();
    std::vector<std::string> words;
    for (int i = 0; i < n; i++) {
        const char *w = ops_getstring();
        words.push_back(w != NULL ? w : "");
    }
    std::vector<const char *> argv;
    for (size_t i = 0; i < words.size(); i++) {
        argv.push_back(words[i].c_str());
    }
    ParsedElement parsed;
    std::string err;
    LeadRubberElement *ele = NULL;
    int rc = parse_element_args((int)argv.size(), argv.empty() ? NULL : &argv[0], &parsed, &err);
    if (rc == 0) {
        rc = make_element(&parsed.spec, &ele, &err);
    }
    if (rc != 0) {
        fprintf(stderr, "WARNING element LeadRubber %s: %s\n",
                words.empty() ? "" : words[0].c_str(), err.c_str());
        return NULL;
    }
    return static_cast<Element *>(ele);
}
