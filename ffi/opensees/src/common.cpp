/*
 * common.cpp -- helpers every part of the shim uses: string formatting and copying, the
 * look-ups of the loaded host library (the OpenSees inside openseespy), and output to a
 * host stream.
 */
#include "shim_internal.h"

#include <dlfcn.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace lrbos {

int g_stream_cstr_slot = -1;
int g_channel_slots[kChannelMethods] = {-1, -1};
const void *g_channel_typeinfo[kChannelClasses] = {NULL, NULL, NULL, NULL};

/* ------------------------------------------------------------- strings -- */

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

/* The object that defines ops_getdomain_: openseespylinux/opensees.so under Python, the
   OpenSees executable (or the library defining the interpreter) under Tcl. The main
   program is not found by its path: its handle is dlopen(NULL), whose look-ups search the
   program and its dependencies. */
void *host_handle() {
    static void *h = NULL;
    if (h == NULL) {
        Dl_info info;
        if (dladdr(reinterpret_cast<void *>(&ops_getdomain_), &info) != 0 &&
            info.dli_fname != NULL) {
            h = dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD);
            if (h == NULL) {
                void *main_program = dlopen(NULL, RTLD_NOW);
                Dl_info main_info;
                if (main_program != NULL && dladdr(dlsym(main_program, "main"), &main_info) != 0 &&
                    main_info.dli_fbase == info.dli_fbase) {
                    h = main_program;
                }
            }
        }
    }
    return h;
}

void *host_sym(const char *name) {
    void *h = host_handle();
    return h == NULL ? NULL : dlsym(h, name);
}

const std::string &host_path() {
    static std::string path;
    Dl_info info;
    if (path.empty() && dladdr(reinterpret_cast<void *>(&ops_getdomain_), &info) != 0 &&
        info.dli_fname != NULL) {
        path = info.dli_fname;
    }
    return path;
}

const void *typeinfo_of(const void *object) {
    void *const *vptr = *reinterpret_cast<void *const *const *>(object);
    return vptr[-1];
}

/* ------------------------------------------------------- host streams -- */

void stream_puts(OPS_Stream &s, const char *text) {
    if (g_stream_cstr_slot < 0) {
        return;
    }
    typedef OPS_Stream &(*put_fn)(OPS_Stream *, const char *);
    void *const *vptr = *reinterpret_cast<void *const *const *>(&s);
    reinterpret_cast<put_fn>(vptr[g_stream_cstr_slot])(&s, text);
}

namespace {

/* The channel's slot for `method`, or -1 with the reason. */
int channel_slot(Channel &c, int method, std::string *why) {
    const int slot = g_channel_slots[method];
    if (slot < 0) {
        *why = "the ABI guard found no Channel slots";
        return -1;
    }
    const void *ti = typeinfo_of(&c);
    for (int k = 0; k < kChannelClasses; k++) {
        if (ti != NULL && ti == g_channel_typeinfo[k]) {
            return slot;
        }
    }
    *why = "the channel is not of a class whose slots the ABI guard checked (FileDatastore, "
           "TCP_Socket, UDP_Socket, MPI_Channel)";
    return -1;
}

template <typename Fn> Fn channel_fn(Channel &c, int slot) {
    void *const *vptr = *reinterpret_cast<void *const *const *>(&c);
    return reinterpret_cast<Fn>(vptr[slot]);
}

} // namespace

int channel_send_id(Channel &c, int dbTag, int commitTag, const ID &v, std::string *why) {
    typedef int (*fn)(Channel *, int, int, const ID &, void *);
    const int slot = channel_slot(c, kSendID, why);
    return slot < 0 ? -1 : channel_fn<fn>(c, slot)(&c, dbTag, commitTag, v, NULL);
}

int channel_recv_id(Channel &c, int dbTag, int commitTag, ID &v, std::string *why) {
    typedef int (*fn)(Channel *, int, int, ID &, void *);
    const int slot = channel_slot(c, kRecvID, why);
    return slot < 0 ? -1 : channel_fn<fn>(c, slot)(&c, dbTag, commitTag, v, NULL);
}

} // namespace lrbos
