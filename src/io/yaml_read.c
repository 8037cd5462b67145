/* Internal YAML reading helpers for the loaders (see yaml_read.h). */
#include "io/yaml_read.h"

#include "util/errors.h"
#include "util/input_file.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "util/suggest.h"

fmb_status fmbi_yaml_fail(const fmbi_yaml *y, fmb_status status, int line, const char *where,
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

/* The whole file into *text (malloc'd, NUL-terminated, *len bytes): a regular file of at
 * most FMB_YAML_MAX_BYTES (util/input_file.h: a FIFO or a device is refused unread). */
static fmb_status read_text(const fmbi_yaml *y, const char *path, char **text, size_t *len) {
  return fmbi_input_read(path, FMB_YAML_MAX_BYTES, NULL, text, len, y->err);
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

/* 1 if the line beginning at s[i] starts, after its indentation and any "- " of block
 * sequences, with the explicit-key indicator '?' (followed by a blank, a line break or the end
 * of the text). */
static int explicit_key_line(const unsigned char *s, size_t len, size_t i) {
  for (;;) {
    while (i < len && (s[i] == ' ' || s[i] == '\t'))
      i++;
    if (i + 1 < len && s[i] == '-' && (s[i + 1] == ' ' || s[i + 1] == '\t'))
      i++;
    else
      break;
  }
  return i < len && s[i] == '?' &&
         (i + 1 == len || s[i + 1] == ' ' || s[i + 1] == '\t' || s[i + 1] == '\n' ||
          s[i + 1] == '\r');
}

/* 1 if the line beginning at s[i] holds the explicit-key indicator further on: a '?' followed
 * by a blank or the line's end, outside quotes and comments, after a blank that follows ':',
 * '-', '[', '{' or ',' (a key's value, a sequence entry, a flow collection), as in
 * "key: ? a:<tab>?", which libfyaml 0.7.12 crashes on as on the line-start form. */
static int explicit_key_inside(const unsigned char *s, size_t len, size_t i) {
  char quote = 0;
  unsigned char prev = 0; /* the last character that is not a blank */
  for (; i < len && s[i] != '\n' && s[i] != '\r'; i++) {
    unsigned char c = s[i];
    if (quote) {
      if (c == (unsigned char)quote)
        quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < len)
        i++;
      continue;
    }
    if ((c == '"' || c == '\'') && (prev == 0 || strchr(":-[{,", prev)))
      quote = (char)c;
    else if (c == '#' && i > 0 && (s[i - 1] == ' ' || s[i - 1] == '\t'))
      return 0;
    else if (c == '?' && prev && strchr(":-[{,", prev) && (s[i - 1] == ' ' || s[i - 1] == '\t') &&
             (i + 1 == len || strchr(" \t\r\n", s[i + 1])))
      return 1;
    if (c != ' ' && c != '\t')
      prev = c;
  }
  return 0;
}

/* The text must be UTF-8 holding only the characters YAML allows (so no NUL byte): libfyaml
 * 0.7.12 loops forever on some other texts (a '%' directive line with a byte that is not
 * UTF-8) and takes others silently (such a byte in a plain scalar); it crashes on some explicit
 * keys ("? t:<tab>?" on a line of its own), which flexmb's formats never use. The failure names the
 * line and the byte offset (from 0) of the first offending byte. */
static fmb_status check_text(const fmbi_yaml *y, const char *text, size_t len) {
  const unsigned char *s = (const unsigned char *)text;
  int line = 1;
  size_t bol = 0; /* offset of the line's first byte */
  for (size_t i = 0; i < len;) {
    if (i == bol && explicit_key_line(s, len, i))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "",
                            "a line that begins with the explicit-key indicator '?': flexmb's "
                            "files write every key plainly ('key: value'; libfyaml 0.7.12 "
                            "crashes on some explicit keys); quote a text that begins with '?'");
    if (i == bol && explicit_key_inside(s, len, i))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "",
                            "a line that holds the explicit-key indicator '?' (a '?' and a blank "
                            "after ':', '-' or a flow bracket): flexmb's files write every key "
                            "plainly ('key: value'; libfyaml 0.7.12 crashes on some explicit "
                            "keys); quote a text that begins with '?'");
    unsigned long cp = 0;
    int k = utf8_decode(s + i, len - i, &cp);
    if (!k)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "",
                            "the file is not valid UTF-8: byte 0x%02x at byte offset %zu (column "
                            "%zu) does not begin a well-formed UTF-8 character",
                            s[i], i, i - bol + 1);
    if (!yaml_printable(cp)) {
      if (cp == 0)
        return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "",
                              "NUL byte at byte offset %zu (column %zu): a YAML file is text", i,
                              i - bol + 1);
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "",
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
static fmb_status yaml_open(fmbi_yaml *y, const char *path, char *text, size_t len, fmb_error *err,
                            struct fy_node **root) {
  y->file = path;
  y->err = err;
  y->doc = NULL;
  y->user = NULL;
  y->text = NULL;
  y->load = NULL;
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
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, 0, "", "out of memory creating parser");
  }
  fy_diag_set_collect_errors(diag, true);
  struct fy_parse_cfg pcfg;
  memset(&pcfg, 0, sizeof pcfg);
  pcfg.flags = FYPCF_QUIET; /* duplicate keys stay errors */
  pcfg.diag = diag;
  y->text = text; /* the document reads it in place; freed by fmbi_yaml_close */
  y->doc = fy_document_build_from_string(&pcfg, text, len);
  if (!y->doc) {
    void *it = NULL;
    struct fy_diag_error *e = fy_diag_errors_iterate(diag, &it);
    if (e)
      st = fmbi_yaml_fail(y, FMB_ERR_INPUT, e->line, "", "YAML syntax error: %s",
                          e->msg ? e->msg : "unknown");
    else
      st = fmbi_yaml_fail(y, FMB_ERR_INPUT, 0, "", "file is empty or holds no YAML document");
    fy_diag_destroy(diag);
    free(y->text);
    y->text = NULL;
    return st;
  }
  fy_diag_destroy(diag);
  struct fy_node *r = fy_document_root(y->doc);
  if (!r || !fy_node_is_mapping(r)) {
    st = fmbi_yaml_fail(y, FMB_ERR_INPUT, fmbi_yaml_line(r, 1), "",
                        "the document must be a mapping of fields (got %s)", fmbi_yaml_kind(r));
    fmbi_yaml_close(y);
    return st;
  }
  *root = r;
  return FMB_OK;
}

/* ---------------------------------------------------------------------------------------
 * What the loaders accept of YAML (docs/file_formats.md, "Rules common to every file"): one
 * document per file, no tags, no anchors or aliases. libfyaml reads the first document of a
 * stream and keeps the rest unread, gives a tagged scalar its plain text (`!!str 100` would
 * read as the number 100), and leaves aliases unresolved: each is refused at its line.
 * ------------------------------------------------------------------------------------- */

/* Scan state over the text after the first document: the first line with content. */
typedef struct tail_scan {
  int line;       /* 1-based line of the current character */
  int in_comment; /* inside a comment up to the end of the line */
  int after_cr;   /* the previous character was a CR (a CR LF is one break) */
  int found;      /* line of the first content, 0 if none yet */
} tail_scan;

static void tail_feed(tail_scan *t, const char *p, size_t n) {
  for (size_t i = 0; i < n && !t->found; i++) {
    char c = p[i];
    int cr_lf = t->after_cr && c == '\n';
    t->after_cr = c == '\r';
    if (c == '\n' || c == '\r') {
      t->line += !cr_lf;
      t->in_comment = 0;
    } else if (c == '#') {
      t->in_comment = 1;
    } else if (!t->in_comment && c != ' ' && c != '\t') {
      t->found = t->line;
    }
  }
}

/* The line where a second document starts (0 if none): the first document ends at end (its
 * end mark); after it only blanks and comments may follow. text is the file's text (len
 * bytes) or NULL to read the file's tail. */
static int second_document_line(const fmbi_yaml *y, const char *text, size_t len) {
  struct fy_document_state *ds = fy_document_get_document_state(y->doc);
  const struct fy_mark *end = ds ? fy_document_state_end_mark(ds) : NULL;
  if (!end)
    return 0;
  size_t pos = end->input_pos, back = pos < 3 ? pos : 3;
  tail_scan t = {end->line + 1, 0, 0, 0};
  char marker[3] = {0, 0, 0};
  if (text) {
    if (pos > len)
      return 0;
    memcpy(marker, text + pos - back, back);
    tail_feed(&t, text + pos, len - pos);
  } else {
    struct stat sb; /* a pipe was read once already: opening it again would wait for ever */
    FILE *fp = stat(y->file, &sb) == 0 && S_ISREG(sb.st_mode) ? fopen(y->file, "rb") : NULL;
    if (!fp)
      return 0; /* it was just read: the parse stands */
    char buf[4096];
    size_t got = 0;
    if (fseek(fp, (long)(pos - back), SEEK_SET) == 0 && fread(marker, 1, back, fp) == back)
      while (!t.found && (got = fread(buf, 1, sizeof buf, fp)) > 0)
        tail_feed(&t, buf, got);
    fclose(fp);
  }
  /* a document ended by the start of the next ("---", maybe with nothing after it) */
  if (fy_document_state_end_implicit(ds) && back == 3 && !memcmp(marker, "---", 3))
    return end->line + 1;
  return t.found;
}

/* "!!str" for libfyaml's "tag:yaml.org,2002:str" (others as written), into buf. */
static const char *tag_text(const char *tag, size_t len, char *buf, size_t bufsz) {
  static const char core[] = "tag:yaml.org,2002:";
  size_t cl = sizeof core - 1;
  if (len >= cl && !memcmp(tag, core, cl))
    snprintf(buf, bufsz, "!!%.*s", (int)(len - cl > 40 ? 40 : len - cl), tag + cl);
  else
    snprintf(buf, bufsz, "%.*s", (int)(len > 40 ? 40 : len), tag);
  return buf;
}

/* Node n (under key, whose line is key_line, for messages) and everything in it: no tag,
 * anchor or alias. A collection's tag or anchor is written before its first item: its line
 * is the tag's, else the key's. */
static fmb_status check_plain_node(const fmbi_yaml *y, struct fy_node *n, const char *key,
                                   int key_line, int depth) {
  if (!n)
    return FMB_OK;
  size_t len = 0;
  const char *tag = fy_node_get_tag(n, &len);
  struct fy_anchor *anchor = fy_node_get_anchor(n);
  struct fy_token *tt = tag ? fy_node_get_tag_token(n) : NULL;
  const struct fy_mark *tm = tt ? fy_token_start_mark(tt) : NULL;
  int line = tm                     ? tm->line + 1
             : fy_node_is_scalar(n) ? fmbi_yaml_line(n, key_line)
             : key_line > 0         ? key_line
                                    : fmbi_yaml_line(n, 0);
  char buf[64];
  if (tag)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, key,
                          "the YAML tag '%s' is not accepted: flexmb files take no tags (a number "
                          "is written plain, a string plain or quoted)",
                          tag_text(tag, len, buf, sizeof buf));
  if (anchor || fy_node_is_alias(n)) {
    const char *name = anchor ? fy_anchor_get_text(anchor, &len) : fy_node_get_scalar(n, &len);
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, key,
                          "the YAML %s '%c%.*s' is not accepted: flexmb files take no anchors or "
                          "aliases (write the values out)",
                          anchor ? "anchor" : "alias", anchor ? '&' : '*',
                          (int)(name && len < 40 ? len : 0), name ? name : "");
  }
  if (depth > 256)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, key, "the document is nested too deeply");
  fmb_status st = FMB_OK;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *p;
    while (!st && (p = fy_node_mapping_iterate(n, &it))) {
      struct fy_node *k = fy_node_pair_key(p);
      char name[FMB_NAME_MAX];
      size_t kl = 0;
      const char *ks =
          k && fy_node_is_scalar(k) && !fy_node_is_alias(k) ? fy_node_get_scalar(k, &kl) : NULL;
      snprintf(name, sizeof name, "%.*s", (int)(ks && kl < sizeof name ? kl : 0), ks ? ks : "");
      int kl_line = fmbi_yaml_line(k, line);
      st = check_plain_node(y, k, key, kl_line, depth + 1);
      if (!st)
        st = check_plain_node(y, fy_node_pair_value(p), name[0] ? name : key, kl_line, depth + 1);
    }
  } else if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    while (!st && (item = fy_node_sequence_iterate(n, &it)))
      st = check_plain_node(y, item, key, 0, depth + 1);
  }
  return st;
}

/* The rules above on an open document (closed on failure). */
static fmb_status check_document(fmbi_yaml *y, const char *text, size_t len, struct fy_node *root) {
  int second = second_document_line(y, text, len);
  fmb_status st = FMB_OK;
  if (second > 0)
    st = fmbi_yaml_fail(y, FMB_ERR_INPUT, second, "",
                        "a second YAML document starts here: a flexmb file holds one document "
                        "(remove the '---' line and what follows it, or split the file)");
  if (!st)
    st = check_plain_node(y, root, "", 0, 0);
  if (!st)
    st = fmbi_overrides_apply(y, root); /* --set: before any reader sees the document */
  if (st)
    fmbi_yaml_close(y);
  return st;
}

fmb_status fmbi_yaml_open(fmbi_yaml *y, const char *path, fmb_error *err, struct fy_node **root) {
  return fmbi_yaml_open_opts(y, path, NULL, err, root);
}

fmb_status fmbi_yaml_open_opts(fmbi_yaml *y, const char *path, const fmb_load_options *load,
                               fmb_error *err, struct fy_node **root) {
  fmb_status st = yaml_open(y, path, NULL, 0, err, root);
  y->load = load;
  return st ? st : check_document(y, NULL, 0, *root);
}

fmb_status fmbi_yaml_open_text(fmbi_yaml *y, const char *path, char *text, size_t len,
                               fmb_error *err, struct fy_node **root) {
  fmb_status st = yaml_open(y, path, text, len, err, root);
  return st ? st : check_document(y, y->text, len, *root);
}

void fmbi_yaml_close(fmbi_yaml *y) {
  if (y->doc)
    fy_document_destroy(y->doc);
  y->doc = NULL;
  free(y->text);
  y->text = NULL;
}

void *fmbi_yaml_load(const char *path, fmb_error *err, const char *what, size_t size,
                     fmbi_yaml_read_fn read, void (*destroy)(void *)) {
  return fmbi_yaml_load_opts(path, NULL, err, what, size, read, destroy);
}

void *fmbi_yaml_load_opts(const char *path, const fmb_load_options *opt, fmb_error *err,
                          const char *what, size_t size, fmbi_yaml_read_fn read,
                          void (*destroy)(void *)) {
  fmb_error local;
  if (!err)
    err = &local;
  fmb_error_clear(err);
  fmbi_yaml y = {path, err, NULL, NULL, NULL, opt};
  if (!path || strlen(path) >= FMB_PATH_MAX) {
    fmbi_yaml_fail(&y, FMB_ERR_INPUT, 0, "", "no %s given, or its path is too long", what);
    return NULL;
  }
  struct fy_node *root;
  if (fmbi_yaml_open_opts(&y, path, opt, err, &root))
    return NULL;
  void *obj = calloc(1, size);
  fmb_status st = obj ? FMB_OK : fmbi_yaml_fail(&y, FMB_ERR_NOMEM, 0, "", "out of memory");
  if (!st)
    st = read(&y, root, obj);
  fmbi_yaml_close(&y);
  if (st) {
    destroy(obj);
    return NULL;
  }
  return obj;
}

int fmbi_yaml_line(struct fy_node *n, int fallback) {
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
    return p ? fmbi_yaml_line(fy_node_pair_key(p), fallback) : fallback;
  }
  case FYNT_SEQUENCE: {
    void *it = NULL;
    struct fy_node *item = fy_node_sequence_iterate(n, &it);
    return item ? fmbi_yaml_line(item, fallback) : fallback;
  }
  }
  return fallback;
}

int fmbi_yaml_is_null(struct fy_node *n) {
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

const char *fmbi_yaml_kind(struct fy_node *n) {
  if (fmbi_yaml_is_null(n))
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
  if (n && fy_node_is_scalar(n) && !fmbi_yaml_is_null(n)) {
    char tmp[64];
    snprintf(buf, bufsz, "%s'%s'", fy_node_get_style(n) == FYNS_PLAIN ? "" : "the quoted string ",
             scalar_text(n, tmp, sizeof tmp));
    return buf;
  }
  snprintf(buf, bufsz, "%s", fmbi_yaml_kind(n));
  return buf;
}

static int key_is(struct fy_node *k, const char *key) {
  size_t len = 0;
  const char *s = k && fy_node_is_scalar(k) ? fy_node_get_scalar(k, &len) : NULL;
  return s && len == strlen(key) && !memcmp(s, key, len);
}

fmb_status fmbi_yaml_check_keys(const fmbi_yaml *y, struct fy_node *map, int map_line,
                                const char *where, const char *const *allowed) {
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p);
    int line = fmbi_yaml_line(k, map_line);
    if (!k || !fy_node_is_scalar(k))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "field names must be scalars");
    int ok = 0;
    for (int i = 0; allowed[i]; i++)
      if (key_is(k, allowed[i]))
        ok = 1;
    if (!ok) {
      char list[512] = "", name[64], hint[96] = "";
      size_t used = 0;
      for (int i = 0; allowed[i] && used < sizeof list; i++)
        used +=
            (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", allowed[i]);
      scalar_text(k, name, sizeof name);
      const char *close = fmb_suggest_list(name, allowed);
      if (close)
        snprintf(hint, sizeof hint, "did you mean '%s'? ", close);
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                            "unknown field '%s' (%sexpected one of: %s)", name, hint, list);
    }
  }
  return FMB_OK;
}

struct fy_node *fmbi_yaml_get(struct fy_node *map, const char *key, int *line) {
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p);
    if (key_is(k, key)) {
      struct fy_node *v = fy_node_pair_value(p);
      if (line)
        *line = fmbi_yaml_line(k, 0); /* the key's line: where the field starts */
      return v ? v : k;               /* a null value still counts as present */
    }
  }
  return NULL;
}

fmb_status fmbi_yaml_require(const fmbi_yaml *y, struct fy_node *map, int map_line,
                             const char *where, const char *key, struct fy_node **val, int *line) {
  *val = fmbi_yaml_get(map, key, line);
  if (!*val) {
    *line = map_line;
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, map_line, where, "missing required field '%s'", key);
  }
  return FMB_OK;
}

int fmbi_yaml_number_quick(struct fy_node *n, double *out) {
  if (!n || !fy_node_is_scalar(n) || fy_node_get_style(n) != FYNS_PLAIN)
    return 0;
  size_t len = 0;
  const char *t = fy_node_get_scalar(n, &len);
  return fmbi_number_plain(t, len, out);
}

/* t[0..len) NUL-terminated in stack (sz bytes) or, when longer, in memory of its own (free it
 * when it is not stack); NULL out of memory. Numbers have no fixed length. */
static char *text_copy(const char *t, size_t len, char *stack, size_t sz) {
  char *buf = len < sz ? stack : malloc(len + 1);
  if (buf) {
    memcpy(buf, t, len);
    buf[len] = '\0';
  }
  return buf;
}

int fmbi_number_plain(const char *t, size_t len, double *out) {
  if (!t || len == 0)
    return 0;
  /* only plain decimal numbers; anything else (null, .nan, inf, hex) takes the full path */
  for (size_t i = 0; i < len; i++) {
    char c = t[i];
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return 0;
  }
  if (t[0] == '.' || (len > 1 && (t[0] == '-' || t[0] == '+') && t[1] == '.'))
    return 0;
  char stack[80], *buf = text_copy(t, len, stack, sizeof stack), *end = NULL;
  if (!buf)
    return 0;
  double v = strtod(buf, &end);
  int ok = end != buf && *end == '\0' && isfinite(v);
  if (buf != stack)
    free(buf);
  if (ok)
    *out = v;
  return ok;
}

fmb_status fmbi_yaml_number(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                            const char *field, double *out) {
  char stack[80], g[96];
  line = fmbi_yaml_line(n, line);
  if (!n || !fy_node_is_scalar(n) || fmbi_yaml_is_null(n) || fy_node_get_style(n) != FYNS_PLAIN)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a number, got %s", field,
                          got(n, g, sizeof g));
  size_t len = 0;
  const char *t = fy_node_get_scalar(n, &len);
  char *buf = text_copy(t ? t : "", t ? len : 0, stack, sizeof stack);
  if (!buf)
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, where, "out of memory");
  const char *s = buf + (buf[0] == '+' || buf[0] == '-');
  if (s[0] == '.')
    s++; /* YAML's .nan, .inf */
  char *end = NULL;
  double v = strtod(buf, &end);
  fmb_status st = FMB_OK;
  if (!strcasecmp(s, "nan") || !strcasecmp(s, "inf") || !strcasecmp(s, "infinity"))
    st = fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a finite number, got '%s'",
                        field, buf);
  else if (end == buf || *end != '\0' || memchr(buf, '\0', len))
    st = fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a number, got '%s'", field, buf);
  else if (!isfinite(v))
    st = fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a finite number, got '%s'",
                        field, buf);
  else
    *out = v;
  if (buf != stack)
    free(buf);
  return st;
}

fmb_status fmbi_yaml_bound(const fmbi_yaml *y, int line, const char *where, const char *field,
                           double v, double bound, const char *unit) {
  if (fabs(v) <= bound)
    return FMB_OK;
  return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                        "%s = %.6g is beyond its bound: |%s| <= %g%s%s (larger values overflow "
                        "in the products they enter)",
                        field, v, field, bound, unit && unit[0] ? " " : "", unit ? unit : "");
}

fmb_status fmbi_yaml_number_bounded(const fmbi_yaml *y, struct fy_node *n, int line,
                                    const char *where, const char *field, double bound,
                                    const char *unit, double *out) {
  fmb_status st = fmbi_yaml_number(y, n, line, where, field, out);
  return st ? st : fmbi_yaml_bound(y, fmbi_yaml_line(n, line), where, field, *out, bound, unit);
}

fmb_status fmbi_yaml_int(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field, long *out) {
  char buf[80], g[96];
  line = fmbi_yaml_line(n, line);
  if (!n || !fy_node_is_scalar(n) || fmbi_yaml_is_null(n) || fy_node_get_style(n) != FYNS_PLAIN)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be an integer, got %s", field,
                          got(n, g, sizeof g));
  scalar_text(n, buf, sizeof buf);
  char *end = NULL;
  errno = 0;
  long v = strtol(buf, &end, 10);
  if (end == buf || *end != '\0' || errno == ERANGE || v > 1000000000L || v < -1000000000L)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be an integer, got '%s'", field,
                          buf);
  *out = v;
  return FMB_OK;
}

fmb_status fmbi_yaml_bool(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                          const char *field, int *out) {
  char buf[16], g[96];
  line = fmbi_yaml_line(n, line);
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
  return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be true or false, got %s", field,
                        got(n, g, sizeof g));
}

fmb_status fmbi_yaml_string(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                            const char *field, char *buf, size_t bufsz) {
  char g[96];
  line = fmbi_yaml_line(n, line);
  if (!n || !fy_node_is_scalar(n) || fmbi_yaml_is_null(n) || fy_node_is_alias(n))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be a string, got %s", field,
                          got(n, g, sizeof g));
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  if (!s || len >= bufsz || memchr(s, '\0', len))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s is too long (at most %zu characters)",
                          field, bufsz - 1);
  memcpy(buf, s, len);
  buf[len] = '\0';
  return FMB_OK;
}

fmb_status fmbi_yaml_text(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                          const char *field) {
  char g[96];
  if (!n || !fy_node_is_scalar(n) || fmbi_yaml_is_null(n) || fy_node_is_alias(n))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, fmbi_yaml_line(n, line), where,
                          "%s must be a string, got %s", field, got(n, g, sizeof g));
  return FMB_OK;
}

fmb_status fmbi_yaml_seq(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field, int *count) {
  char g[96];
  if (!n || !fy_node_is_sequence(n))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, fmbi_yaml_line(n, line), where,
                          "%s must be a sequence, got %s", field, got(n, g, sizeof g));
  *count = fy_node_sequence_item_count(n);
  return FMB_OK;
}

fmb_status fmbi_yaml_map(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field) {
  char g[96];
  if (!n || !fy_node_is_mapping(n))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, fmbi_yaml_line(n, line), where,
                          "%s must be a mapping, got %s", field, got(n, g, sizeof g));
  return FMB_OK;
}

fmb_status fmbi_yaml_vec(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field, int count, double *out) {
  int len = 0;
  fmb_status st = fmbi_yaml_seq(y, n, line, where, field, &len);
  if (st)
    return st;
  if (len != count)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must have %d values, found %d", field,
                          count, len);
  void *it = NULL;
  struct fy_node *item;
  int i = 0;
  while ((item = fy_node_sequence_iterate(n, &it))) {
    char f[FMB_NAME_MAX + 16];
    snprintf(f, sizeof f, "%s[%d]", field, i);
    if ((st = fmbi_yaml_number(y, item, line, where, f, &out[i])))
      return st;
    i++;
  }
  return FMB_OK;
}

struct fy_node *fmbi_yaml_item(struct fy_node *seq, int i) {
  return fy_node_sequence_get_by_index(seq, i);
}

fmb_status fmbi_yaml_header(const fmbi_yaml *y, struct fy_node *root, const char *format) {
  struct fy_node *n;
  int line = 1;
  char fmt[64];
  long version;
  fmb_status st;
  if ((st = fmbi_yaml_require(y, root, 1, "", "format", &n, &line)))
    return st;
  if ((st = fmbi_yaml_string(y, n, line, "", "format", fmt, sizeof fmt)) || strcmp(fmt, format))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "", "format must be '%s' (this is not a %s file)",
                          format, format);
  if ((st = fmbi_yaml_require(y, root, 1, "", "version", &n, &line)))
    return st;
  if ((st = fmbi_yaml_int(y, n, line, "", "version", &version)))
    return st;
  if (version != 1)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "",
                          "unsupported %s version %ld (this reader knows version 1)", format,
                          version);
  return FMB_OK;
}

int fmbi_path_join_dir(const char *path, const char *rel, char *out, size_t outsz) {
  const char *slash = strrchr(path, '/');
  int n;
  if (rel[0] == '/' || !slash)
    n = snprintf(out, outsz, "%s", rel);
  else
    n = snprintf(out, outsz, "%.*s/%s", (int)(slash - path), path, rel);
  return (n < 0 || (size_t)n >= outsz) ? -1 : 0;
}
