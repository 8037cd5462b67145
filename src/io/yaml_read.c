/* Internal YAML reading helpers for the loaders (see yaml_read.h). */
#include "io/yaml_read.h"

#include "util/errors.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

fmb_status fmb_yaml_fail(const fmb_yaml *y, fmb_status status, int line, const char *where,
                         const char *fmt, ...) {
  char msg[sizeof y->err->msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap); /* first: an argument may be the record's own text */
  va_end(ap);
  return fmb_errorf(y->err, status, y->file, line, where, "%s", msg);
}

/* ---------------------------------------------------------------------------------------
 * The text guard: what libfyaml is given has been checked here first
 * ------------------------------------------------------------------------------------- */

/* The whole file into *text (malloc'd, NUL-terminated, *len bytes, at most
 * FMB_YAML_MAX_BYTES). */
static fmb_status read_text(const fmb_yaml *y, const char *path, char **text, size_t *len) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, 0, "", "cannot open file: %s", strerror(errno));
  char *buf = NULL;
  size_t cap = 0, n = 0;
  fmb_status st = FMB_OK;
  for (;;) {
    if (n + 65536 + 1 > cap) {
      size_t nc = cap ? 2 * cap : 65536 + 1;
      char *b = realloc(buf, nc);
      if (!b) {
        st = fmb_yaml_fail(y, FMB_ERR_NOMEM, 0, "", "out of memory reading the file");
        break;
      }
      buf = b, cap = nc;
    }
    size_t got = fread(buf + n, 1, 65536, fp);
    n += got;
    if (n > FMB_YAML_MAX_BYTES) {
      st = fmb_yaml_fail(y, FMB_ERR_INPUT, 0, "", "file is larger than %d MiB",
                         FMB_YAML_MAX_BYTES >> 20);
      break;
    }
    if (got < 65536) {
      if (ferror(fp))
        st = fmb_yaml_fail(y, FMB_ERR_INPUT, 0, "", "cannot read it: %s", strerror(errno));
      break;
    }
  }
  fclose(fp);
  if (st) {
    free(buf);
    return st;
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return FMB_OK;
}

/* Length of the UTF-8 sequence at s (n bytes left) and its code point in *cp; 0 if the bytes
 * are not well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF). */
static int utf8_decode(const unsigned char *s, size_t n, unsigned long *cp) {
  unsigned char c = s[0];
  int len;
  unsigned long v, min;
  if (c < 0x80) {
    *cp = c;
    return 1;
  }
  if (c >= 0xc2 && c <= 0xdf)
    len = 2, v = c & 0x1f, min = 0x80;
  else if (c >= 0xe0 && c <= 0xef)
    len = 3, v = c & 0x0f, min = 0x800;
  else if (c >= 0xf0 && c <= 0xf4)
    len = 4, v = c & 0x07, min = 0x10000;
  else
    return 0; /* a continuation byte, 0xc0, 0xc1 or 0xf5..0xff */
  if ((size_t)len > n)
    return 0;
  for (int i = 1; i < len; i++) {
    if ((s[i] & 0xc0) != 0x80)
      return 0;
    v = (v << 6) | (s[i] & 0x3f);
  }
  if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff))
    return 0;
  *cp = v;
  return len;
}

/* YAML 1.2 §5.1: the characters a stream may hold (tab, line breaks, printable ASCII, U+0085,
 * U+00A0 and above except surrogates, U+FFFE and U+FFFF). */
static int yaml_printable(unsigned long cp) {
  return cp == 0x09 || cp == 0x0a || cp == 0x0d || (cp >= 0x20 && cp <= 0x7e) || cp == 0x85 ||
         (cp >= 0xa0 && cp != 0xfffe && cp != 0xffff);
}

/* The text must be UTF-8 holding only the characters YAML allows (so no NUL byte): libfyaml
 * 0.7.12 loops forever on some other texts (a '%' directive line with a byte that is not
 * UTF-8) and takes others silently (such a byte in a plain scalar). The failure names the line
 * and the byte offset (from 0) of the first offending byte. */
static fmb_status check_text(const fmb_yaml *y, const char *text, size_t len) {
  const unsigned char *s = (const unsigned char *)text;
  int line = 1;
  size_t bol = 0; /* offset of the line's first byte */
  for (size_t i = 0; i < len;) {
    unsigned long cp = 0;
    int k = utf8_decode(s + i, len - i, &cp);
    if (!k)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "",
                           "the file is not valid UTF-8: byte 0x%02x at byte offset %zu (column "
                           "%zu) does not begin a well-formed UTF-8 character",
                           s[i], i, i - bol + 1);
    if (!yaml_printable(cp)) {
      if (cp == 0)
        return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "",
                             "NUL byte at byte offset %zu (column %zu): a YAML file is text", i,
                             i - bol + 1);
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "",
                           "character U+%04lX at byte offset %zu (column %zu) is not allowed "
                           "in YAML (a control character or a non-character)",
                           cp, i, i - bol + 1);
    }
    i += (size_t)k;
    if (cp == '\n' || (cp == '\r' && (i >= len || s[i] != '\n'))) {
      line++;
      bol = i;
    }
  }
  return FMB_OK;
}

/* text: NULL to read path, or the file's text (malloc'd, len bytes; the document takes it) */
static fmb_status yaml_open(fmb_yaml *y, const char *path, char *text, size_t len, fmb_error *err,
                            struct fy_node **root) {
  y->file = path;
  y->err = err;
  y->doc = NULL;
  y->user = NULL;
  y->text = NULL;
  *root = NULL;
  fmb_status st = text ? FMB_OK : read_text(y, path, &text, &len);
  if (st)
    return st;
  if ((st = check_text(y, text, len))) {
    free(text);
    return st;
  }

  /* Collect libfyaml's diagnostics instead of letting it print them. */
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;
  dcfg.colorize = false;
  struct fy_diag *diag = fy_diag_create(&dcfg);
  if (!diag) {
    free(text);
    return fmb_yaml_fail(y, FMB_ERR_NOMEM, 0, "", "out of memory creating parser");
  }
  fy_diag_set_collect_errors(diag, true);
  struct fy_parse_cfg pcfg;
  memset(&pcfg, 0, sizeof pcfg);
  pcfg.flags = FYPCF_QUIET; /* duplicate keys stay errors */
  pcfg.diag = diag;
  y->text = text; /* the document reads it in place; freed by fmb_yaml_close */
  y->doc = fy_document_build_from_string(&pcfg, text, len);
  if (!y->doc) {
    void *it = NULL;
    struct fy_diag_error *e = fy_diag_errors_iterate(diag, &it);
    if (e)
      st = fmb_yaml_fail(y, FMB_ERR_INPUT, e->line, "", "YAML syntax error: %s",
                         e->msg ? e->msg : "unknown");
    else
      st = fmb_yaml_fail(y, FMB_ERR_INPUT, 0, "", "file is empty or holds no YAML document");
    fy_diag_destroy(diag);
    free(y->text);
    y->text = NULL;
    return st;
  }
  fy_diag_destroy(diag);
  struct fy_node *r = fy_document_root(y->doc);
  if (!r || !fy_node_is_mapping(r)) {
    st = fmb_yaml_fail(y, FMB_ERR_INPUT, fmb_yaml_line(r, 1), "",
                       "the document must be a mapping of fields (got %s)", fmb_yaml_kind(r));
    fmb_yaml_close(y);
    return st;
  }
  *root = r;
  return FMB_OK;
}

fmb_status fmb_yaml_open(fmb_yaml *y, const char *path, fmb_error *err, struct fy_node **root) {
  return yaml_open(y, path, NULL, 0, err, root);
}

fmb_status fmb_yaml_open_text(fmb_yaml *y, const char *path, char *text, size_t len, fmb_error *err,
                              struct fy_node **root) {
  return yaml_open(y, path, text, len, err, root);
}

void fmb_yaml_close(fmb_yaml *y) {
  if (y->doc)
    fy_document_destroy(y->doc);
  y->doc = NULL;
  free(y->text);
  y->text = NULL;
}

void *fmb_yaml_load(const char *path, fmb_error *err, const char *what, size_t size,
                    fmb_yaml_read_fn read, void (*destroy)(void *)) {
  fmb_error local;
  if (!err)
    err = &local;
  fmb_error_clear(err);
  fmb_yaml y = {path, err, NULL, NULL, NULL};
  if (!path || strlen(path) >= FMB_PATH_MAX) {
    fmb_yaml_fail(&y, FMB_ERR_INPUT, 0, "", "no %s given, or its path is too long", what);
    return NULL;
  }
  struct fy_node *root;
  if (fmb_yaml_open(&y, path, err, &root))
    return NULL;
  void *obj = calloc(1, size);
  fmb_status st = obj ? FMB_OK : fmb_yaml_fail(&y, FMB_ERR_NOMEM, 0, "", "out of memory");
  if (!st)
    st = read(&y, root, obj);
  fmb_yaml_close(&y);
  if (st) {
    destroy(obj);
    return NULL;
  }
  return obj;
}

int fmb_yaml_line(struct fy_node *n, int fallback) {
  if (!n)
    return fallback;
  switch (fy_node_get_type(n)) {
  case FYNT_SCALAR: {
    struct fy_token *t = fy_node_get_scalar_token(n);
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    return m ? m->line + 1 : fallback;
  }
  case FYNT_MAPPING: {
    void *it = NULL;
    struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
    return p ? fmb_yaml_line(fy_node_pair_key(p), fallback) : fallback;
  }
  case FYNT_SEQUENCE: {
    void *it = NULL;
    struct fy_node *item = fy_node_sequence_iterate(n, &it);
    return item ? fmb_yaml_line(item, fallback) : fallback;
  }
  }
  return fallback;
}

int fmb_yaml_is_null(struct fy_node *n) {
  if (!n)
    return 1;
  if (!fy_node_is_scalar(n) || fy_node_get_style(n) != FYNS_PLAIN)
    return 0;
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  if (!s || len == 0)
    return 1;
  return (len == 1 && s[0] == '~') ||
         (len == 4 && (!memcmp(s, "null", 4) || !memcmp(s, "Null", 4) || !memcmp(s, "NULL", 4)));
}

const char *fmb_yaml_kind(struct fy_node *n) {
  if (fmb_yaml_is_null(n))
    return "nothing (null)";
  switch (fy_node_get_type(n)) {
  case FYNT_MAPPING:
    return "a mapping";
  case FYNT_SEQUENCE:
    return "a sequence";
  default:
    break;
  }
  return fy_node_get_style(n) == FYNS_PLAIN ? "a plain scalar" : "a quoted string";
}

/* Scalar text as a NUL-terminated copy in buf (truncated), for messages. */
static const char *scalar_text(struct fy_node *n, char *buf, size_t bufsz) {
  size_t len = 0;
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar(n, &len) : NULL;
  if (!s)
    s = "";
  if (len >= bufsz)
    len = bufsz - 1;
  memcpy(buf, s, len);
  buf[len] = '\0';
  return buf;
}

/* What a node is, for "got ..." in messages: the scalar's text or the kind. */
static const char *got(struct fy_node *n, char *buf, size_t bufsz) {
  if (n && fy_node_is_scalar(n) && !fmb_yaml_is_null(n)) {
    char tmp[64];
    snprintf(buf, bufsz, "%s'%s'", fy_node_get_style(n) == FYNS_PLAIN ? "" : "the quoted string ",
             scalar_text(n, tmp, sizeof tmp));
    return buf;
  }
  snprintf(buf, bufsz, "%s", fmb_yaml_kind(n));
  return buf;
}

static int key_is(struct fy_node *k, const char *key) {
  size_t len = 0;
  const char *s = k && fy_node_is_scalar(k) ? fy_node_get_scalar(k, &len) : NULL;
  return s && len == strlen(key) && !memcmp(s, key, len);
}

fmb_status fmb_yaml_check_keys(const fmb_yaml *y, struct fy_node *map, int map_line,
                               const char *where, const char *const *allowed) {
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p);
    int line = fmb_yaml_line(k, map_line);
    if (!k || !fy_node_is_scalar(k))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "field names must be scalars");
    int ok = 0;
    for (int i = 0; allowed[i]; i++)
      if (key_is(k, allowed[i]))
        ok = 1;
    if (!ok) {
      char list[512] = "", name[64];
      size_t used = 0;
      for (int i = 0; allowed[i] && used < sizeof list; i++)
        used +=
            (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", allowed[i]);
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                           "unknown field '%s' (expected one of: %s)",
                           scalar_text(k, name, sizeof name), list);
    }
  }
  return FMB_OK;
}

struct fy_node *fmb_yaml_get(struct fy_node *map, const char *key, int *line) {
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p);
    if (key_is(k, key)) {
      struct fy_node *v = fy_node_pair_value(p);
      if (line)
        *line = fmb_yaml_line(k, 0); /* the key's line: where the field starts */
      return v ? v : k;              /* a null value still counts as present */
    }
  }
  return NULL;
}

fmb_status fmb_yaml_require(const fmb_yaml *y, struct fy_node *map, int map_line, const char *where,
                            const char *key, struct fy_node **val, int *line) {
  *val = fmb_yaml_get(map, key, line);
  if (!*val) {
    *line = map_line;
    return fmb_yaml_fail(y, FMB_ERR_INPUT, map_line, where, "missing required field '%s'", key);
  }
  return FMB_OK;
}

int fmb_yaml_number_quick(struct fy_node *n, double *out) {
  if (!n || !fy_node_is_scalar(n) || fy_node_get_style(n) != FYNS_PLAIN)
    return 0;
  size_t len = 0;
  const char *t = fy_node_get_scalar(n, &len);
  return fmb_number_plain(t, len, out);
}

int fmb_number_plain(const char *t, size_t len, double *out) {
  char buf[80];
  if (!t || len == 0 || len >= sizeof buf)
    return 0;
  memcpy(buf, t, len);
  buf[len] = '\0';
  /* only plain decimal numbers; anything else (null, .nan, inf, hex) takes the full path */
  for (size_t i = 0; i < len; i++) {
    char c = buf[i];
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return 0;
  }
  if (buf[0] == '.' || ((buf[0] == '-' || buf[0] == '+') && buf[1] == '.'))
    return 0;
  char *end = NULL;
  double v = strtod(buf, &end);
  if (end == buf || *end != '\0' || !isfinite(v))
    return 0;
  *out = v;
  return 1;
}

fmb_status fmb_yaml_number(const fmb_yaml *y, struct fy_node *n, int line, const char *where,
                           const char *field, double *out) {
  char buf[80], g[96];
  line = fmb_yaml_line(n, line);
  if (!n || !fy_node_is_scalar(n) || fmb_yaml_is_null(n) || fy_node_get_style(n) != FYNS_PLAIN)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a number, got %s", field,
                         got(n, g, sizeof g));
  size_t len = 0;
  fy_node_get_scalar(n, &len);
  if (len >= sizeof buf)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s: number too long", field);
  scalar_text(n, buf, sizeof buf);
  const char *s = buf + (buf[0] == '+' || buf[0] == '-');
  if (s[0] == '.')
    s++; /* YAML's .nan, .inf */
  if (!strcasecmp(s, "nan") || !strcasecmp(s, "inf") || !strcasecmp(s, "infinity"))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a finite number, got '%s'",
                         field, buf);
  char *end = NULL;
  errno = 0;
  double v = strtod(buf, &end);
  if (end == buf || *end != '\0')
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a number, got '%s'", field,
                         buf);
  if (!isfinite(v))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a finite number, got '%s'",
                         field, buf);
  *out = v;
  return FMB_OK;
}

fmb_status fmb_yaml_int(const fmb_yaml *y, struct fy_node *n, int line, const char *where,
                        const char *field, long *out) {
  char buf[80], g[96];
  line = fmb_yaml_line(n, line);
  if (!n || !fy_node_is_scalar(n) || fmb_yaml_is_null(n) || fy_node_get_style(n) != FYNS_PLAIN)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be an integer, got %s", field,
                         got(n, g, sizeof g));
  scalar_text(n, buf, sizeof buf);
  char *end = NULL;
  errno = 0;
  long v = strtol(buf, &end, 10);
  if (end == buf || *end != '\0' || errno == ERANGE || v > 1000000000L || v < -1000000000L)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be an integer, got '%s'", field,
                         buf);
  *out = v;
  return FMB_OK;
}

fmb_status fmb_yaml_bool(const fmb_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field, int *out) {
  char buf[16], g[96];
  line = fmb_yaml_line(n, line);
  if (n && fy_node_is_scalar(n) && fy_node_get_style(n) == FYNS_PLAIN) {
    scalar_text(n, buf, sizeof buf);
    if (!strcmp(buf, "true") || !strcmp(buf, "True") || !strcmp(buf, "TRUE")) {
      *out = 1;
      return FMB_OK;
    }
    if (!strcmp(buf, "false") || !strcmp(buf, "False") || !strcmp(buf, "FALSE")) {
      *out = 0;
      return FMB_OK;
    }
  }
  return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be true or false, got %s", field,
                       got(n, g, sizeof g));
}

fmb_status fmb_yaml_string(const fmb_yaml *y, struct fy_node *n, int line, const char *where,
                           const char *field, char *buf, size_t bufsz) {
  char g[96];
  line = fmb_yaml_line(n, line);
  if (!n || !fy_node_is_scalar(n) || fmb_yaml_is_null(n) || fy_node_is_alias(n))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a string, got %s", field,
                         got(n, g, sizeof g));
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  if (!s || len >= bufsz || memchr(s, '\0', len))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s is too long (at most %zu characters)",
                         field, bufsz - 1);
  memcpy(buf, s, len);
  buf[len] = '\0';
  return FMB_OK;
}

fmb_status fmb_yaml_seq(const fmb_yaml *y, struct fy_node *n, int line, const char *where,
                        const char *field, int *count) {
  char g[96];
  if (!n || !fy_node_is_sequence(n))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, fmb_yaml_line(n, line), where,
                         "%s must be a sequence, got %s", field, got(n, g, sizeof g));
  *count = fy_node_sequence_item_count(n);
  return FMB_OK;
}

fmb_status fmb_yaml_map(const fmb_yaml *y, struct fy_node *n, int line, const char *where,
                        const char *field) {
  char g[96];
  if (!n || !fy_node_is_mapping(n))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, fmb_yaml_line(n, line), where,
                         "%s must be a mapping, got %s", field, got(n, g, sizeof g));
  return FMB_OK;
}

fmb_status fmb_yaml_vec(const fmb_yaml *y, struct fy_node *n, int line, const char *where,
                        const char *field, int count, double *out) {
  int len = 0;
  fmb_status st = fmb_yaml_seq(y, n, line, where, field, &len);
  if (st)
    return st;
  if (len != count)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must have %d values, found %d", field,
                         count, len);
  void *it = NULL;
  struct fy_node *item;
  int i = 0;
  while ((item = fy_node_sequence_iterate(n, &it))) {
    char f[FMB_NAME_MAX + 16];
    snprintf(f, sizeof f, "%s[%d]", field, i);
    if ((st = fmb_yaml_number(y, item, line, where, f, &out[i])))
      return st;
    i++;
  }
  return FMB_OK;
}

struct fy_node *fmb_yaml_item(struct fy_node *seq, int i) {
  return fy_node_sequence_get_by_index(seq, i);
}

fmb_status fmb_yaml_header(const fmb_yaml *y, struct fy_node *root, const char *format) {
  struct fy_node *n;
  int line = 1;
  char fmt[64];
  long version;
  fmb_status st;
  if ((st = fmb_yaml_require(y, root, 1, "", "format", &n, &line)))
    return st;
  if ((st = fmb_yaml_string(y, n, line, "", "format", fmt, sizeof fmt)) || strcmp(fmt, format))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "", "format must be '%s' (this is not a %s file)",
                         format, format);
  if ((st = fmb_yaml_require(y, root, 1, "", "version", &n, &line)))
    return st;
  if ((st = fmb_yaml_int(y, n, line, "", "version", &version)))
    return st;
  if (version != 1)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "",
                         "unsupported %s version %ld (this reader knows version 1)", format,
                         version);
  return FMB_OK;
}

int fmb_path_join_dir(const char *path, const char *rel, char *out, size_t outsz) {
  const char *slash = strrchr(path, '/');
  int n;
  if (rel[0] == '/' || !slash)
    n = snprintf(out, outsz, "%s", rel);
  else
    n = snprintf(out, outsz, "%.*s/%s", (int)(slash - path), path, rel);
  return (n < 0 || (size_t)n >= outsz) ? -1 : 0;
}
