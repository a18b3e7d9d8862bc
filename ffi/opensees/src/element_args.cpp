/*
 * element_args.cpp -- the element's command-line syntax, as Tcl OpenSees passes it to
 * OPS_LeadRubber (tcl_package.cpp) and as lrbos_add_element_args takes it from Python
 * (the test of the same syntax in openseespy):
 *
 *   element LeadRubber $tag $iNode $jNode <parameters> <options>
 *
 *   <parameters>, exactly one of:
 *     -preset NAME           thesis-lrb | thesis-elastomeric
 *     -file PATH             a parameter file, .toml or .json (the parameter schema)
 *     $v1 $v2 ... $vN        the 18 (12 without lead) flat values of lrb_params_from_values
 *   <options>, in any order, as the built-in bearings (elastomericBearingBoucWen,
 *   LeadRubberX):
 *     -orient $x1 $x2 [$x3 $y1 $y2 $y3] | -orient $y1 $y2 $y3   local axes (2, 3 or 6
 *                            values, the rules of lead_rubber_element's `orient`)
 *     -shearDist $sDratio    shear distance ratio from node I (default 0.5)
 *     -mass $m               total mass, lumped half on each node's translations
 *     -doRayleigh            the domain's Rayleigh damping applies to the element
 *     -rotStiffness $k       elastic bending spring (kN mm/rad; default the parameters')
 *     -torStiffness $k       elastic torsion spring (3-D; default G0 J / Tr)
 *     -units NAME            the model's unit system, kN-mm-s | N-m-s | kip-in-s or an
 *                            explicit FORCE-LENGTH-s (e.g. N-mm-s): the
 *                            parameters (in their own units: presets and flat values
 *                            kN-mm-s, files their `units`) are converted into it; default
 *                            the parameters' own units
 *
 * `argv` starts at $tag (the words after the element type). Every error names the word.
 */
#include "shim_internal.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace lrbos {
namespace {

bool to_double(const char *s, double *x) {
    if (s == NULL || *s == 0) {
        return false;
    }
    char *end = NULL;
    errno = 0;
    *x = strtod(s, &end);
    return end != NULL && *end == 0 && errno != ERANGE;
}

bool to_int(const char *s, int *x) {
    double d;
    if (!to_double(s, &d) || d != floor(d) || fabs(d) > 2147483647.0) {
        return false;
    }
    *x = (int)d;
    return true;
}

/* An option word: "-" followed by a letter (a negative number is a value). */
bool is_option(const char *s) {
    return s != NULL && s[0] == '-' && ((s[1] >= 'a' && s[1] <= 'z') || (s[1] >= 'A' && s[1] <= 'Z'));
}

bool ends_with(const std::string &s, const char *suffix) {
    size_t n = strlen(suffix);
    if (s.size() < n) {
        return false;
    }
    for (size_t i = 0; i < n; i++) {
        char c = s[s.size() - n + i];
        if (c >= 'A' && c <= 'Z') {
            c = (char)(c - 'A' + 'a');
        }
        if (c != suffix[i]) {
            return false;
        }
    }
    return true;
}

const char *kUsage =
    "element LeadRubber $tag $iNode $jNode (-preset NAME | -file PATH.toml|.json | $v1 ... "
    "$v18) <-orient ...> <-shearDist $sDratio> <-mass $m> <-doRayleigh> <-rotStiffness $k> "
    "<-torStiffness $k> <-units kN-mm-s|N-m-s|kip-in-s|FORCE-LENGTH-s>";

} // namespace

int parse_element_args(int argc, const char *const *argv, ParsedElement *out,
                       std::string *err) {
    lrbos_element_spec &s = out->spec;
    memset(&s, 0, sizeof s);
    s.shear_dist = 0.5;
    s.rot_stiffness = -1.0;
    s.tor_stiffness = -1.0;
    out->text.clear();
    out->values.clear();
    out->units.clear();
    if (argc < 3 || argv == NULL) {
        *err = std::string("too few arguments; usage: ") + kUsage;
        return LRBOS_ERR_MODEL;
    }
    const char *names[3] = {"$tag", "$iNode", "$jNode"};
    int *ints[3] = {&s.tag, &s.node_i, &s.node_j};
    for (int k = 0; k < 3; k++) {
        if (!to_int(argv[k], ints[k])) {
            *err = format("%s must be an integer, got '%s'; usage: %s", names[k],
                          argv[k] != NULL ? argv[k] : "", kUsage);
            return LRBOS_ERR_MODEL;
        }
    }
    int i = 3;
    int sources = 0;
    /* flat values: the numbers right after the nodes */
    for (double x; i < argc && !is_option(argv[i]); i++) {
        if (!to_double(argv[i], &x)) {
            *err = format("flat parameter value %d ('%s') is not a number (or an unknown "
                          "option); usage: %s",
                          (int)out->values.size() + 1, argv[i], kUsage);
            return LRBOS_ERR_PARAMS;
        }
        out->values.push_back(x);
    }
    if (!out->values.empty()) {
        s.params_kind = 3;
        sources++;
    }
    for (; i < argc; i++) {
        const std::string opt = argv[i] != NULL ? argv[i] : "";
        /* the number of values each option takes */
        if (opt == "-preset" || opt == "-file") {
            if (i + 1 >= argc) {
                *err = opt + " needs a value";
                return LRBOS_ERR_PARAMS;
            }
            const std::string value = argv[++i];
            sources++;
            if (opt == "-preset") {
                s.params_kind = 0;
                out->text = value;
            } else {
                std::ifstream f(value.c_str(), std::ios::in | std::ios::binary);
                if (!f) {
                    *err = format("-file %s: cannot read the parameter file", value.c_str());
                    return LRBOS_ERR_PARAMS;
                }
                std::ostringstream text;
                text << f.rdbuf();
                out->text = text.str();
                if (ends_with(value, ".json")) {
                    s.params_kind = 2;
                } else if (ends_with(value, ".toml")) {
                    s.params_kind = 1;
                } else {
                    *err = format("-file %s: the parameter file must end in .toml or .json",
                                  value.c_str());
                    return LRBOS_ERR_PARAMS;
                }
            }
        } else if (opt == "-orient") {
            double v[6];
            int n = 0;
            while (i + 1 < argc && !is_option(argv[i + 1]) && n < 7) {
                double x;
                if (!to_double(argv[i + 1], &x)) {
                    *err = format("-orient: '%s' is not a number", argv[i + 1]);
                    return LRBOS_ERR_GEOMETRY;
                }
                if (n < 6) {
                    v[n] = x;
                }
                n++;
                i++;
            }
            if (n != 2 && n != 3 && n != 6) {
                *err = format("-orient takes 2, 3 or 6 values, got %d", n);
                return LRBOS_ERR_GEOMETRY;
            }
            s.has_orient_x = s.has_orient_y = 0;
            if (n == 2) {
                s.has_orient_x = 1;
                s.orient_x[0] = v[0];
                s.orient_x[1] = v[1];
                s.orient_x[2] = 0.0;
            } else if (n == 3) {
                s.has_orient_y = 1;
                memcpy(s.orient_y, v, sizeof s.orient_y);
            } else {
                s.has_orient_x = s.has_orient_y = 1;
                memcpy(s.orient_x, v, sizeof s.orient_x);
                memcpy(s.orient_y, v + 3, sizeof s.orient_y);
            }
        } else if (opt == "-shearDist" || opt == "-mass" || opt == "-rotStiffness" ||
                   opt == "-torStiffness") {
            double x;
            if (i + 1 >= argc || !to_double(argv[i + 1], &x)) {
                *err = opt + " needs a number" +
                       (i + 1 < argc ? std::string(", got '") + argv[i + 1] + "'" : "");
                return LRBOS_ERR_GEOMETRY;
            }
            i++;
            if (opt == "-shearDist") {
                s.shear_dist = x;
            } else if (opt == "-mass") {
                s.mass = x;
            } else if (!(x >= 0.0)) {
                *err = format("%s = %g must be >= 0", opt.c_str(), x);
                return LRBOS_ERR_GEOMETRY;
            } else if (opt == "-rotStiffness") {
                s.rot_stiffness = x;
            } else {
                s.tor_stiffness = x;
            }
        } else if (opt == "-units") {
            if (i + 1 >= argc || is_option(argv[i + 1])) {
                *err = "-units needs a unit system (kN-mm-s, N-m-s, kip-in-s or FORCE-LENGTH-s)";
                return LRBOS_ERR_PARAMS;
            }
            out->units = argv[++i];
        } else if (opt == "-doRayleigh") {
            s.do_rayleigh = 1;
        } else {
            *err = format("unknown option '%s'; usage: %s", opt.c_str(), kUsage);
            return LRBOS_ERR_MODEL;
        }
    }
    if (sources != 1) {
        *err = format("give exactly one of -preset, -file and the flat values (got %d); "
                      "usage: %s",
                      sources, kUsage);
        return LRBOS_ERR_PARAMS;
    }
    if (s.params_kind == 3) {
        s.values = &out->values[0];
        s.n_values = out->values.size();
    } else {
        s.text = out->text.c_str();
        s.text_len = out->text.size();
    }
    s.units = out->units.empty() ? NULL : out->units.c_str();
    return 0;
}

} // namespace lrbos
