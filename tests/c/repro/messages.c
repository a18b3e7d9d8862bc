/*
 * Message reproducers: msg_nul.c and the D7 findings. Observed on ABI 0.1: a TOML error
 * quoted the input line, so an embedded NUL cut the host's C string short; a 100 000-deep
 * nested array gave a 200 KB one-line message; a top-level JSON array said "expected a
 * string". Expected (and checked): every message a clean C string (its returned length,
 * no control character), at most 1024 bytes, and the JSON one saying what is wrong.
 */
#include "repro.h"

static void nul_in_input(repro_log *l) {
    static const char toml[] = "[geometry]\nouter_diameter = 1\0 # rest of the line\n";
    static const char json[] = "{\"a\0\": 1}";
    lrb_params *p = NULL;
    lrb_status rc = lrb_params_from_toml(toml, sizeof toml - 1, &p);
    repro_check(l, rc == LRB_ERR_PARSE && repro_message_clean(1024),
                "msg_nul TOML with an embedded NUL: %s, clean message: %s", lrb_status_name(rc),
                repro_message());
    rc = lrb_params_from_json(json, sizeof json - 1, &p);
    repro_check(l, rc == LRB_ERR_PARSE && repro_message_clean(1024),
                "msg_nul JSON with an embedded NUL: %s, clean message: %s", lrb_status_name(rc),
                repro_message());
    lrb_params_free(p);
}

static void deep_nesting(repro_log *l) {
    const size_t depth = 100000;
    char *text = (char *)malloc(2 * depth + 8);
    size_t i, o = 0;
    lrb_params *p = NULL;
    lrb_status rc;
    memcpy(text, "a = ", 4);
    o = 4;
    for (i = 0; i < depth; i++) {
        text[o++] = '[';
    }
    for (i = 0; i < depth; i++) {
        text[o++] = ']';
    }
    rc = lrb_params_from_toml(text, o, &p);
    repro_check(l, rc == LRB_ERR_PARSE && repro_message_clean(1024),
                "100000-deep TOML array: %s, message of %zu bytes (at most 1024)",
                lrb_status_name(rc), lrb_last_error_message(NULL, 0));
    rc = lrb_params_from_json(text + 4, o - 4, &p);
    repro_check(l, rc == LRB_ERR_PARSE && repro_message_clean(1024) && strstr(repro_message(), "object"),
                "100000-deep JSON array: %s, says an object is expected: %s", lrb_status_name(rc),
                repro_message());
    rc = lrb_params_from_json("[1, 2]", 6, &p);
    repro_check(l, rc == LRB_ERR_PARSE && strstr(repro_message(), "object"),
                "top-level JSON array: %s: %s", lrb_status_name(rc), repro_message());
    lrb_params_free(p);
    free(text);
}

int repro_msg_nul(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    nul_in_input(&l);
    return l.failures;
}

int repro_long_messages(char *buf, size_t len) {
    repro_log l = repro_open(buf, len);
    deep_nesting(&l);
    return l.failures;
}
