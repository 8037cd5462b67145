/*
 * Internal helpers shared by the YAML loaders (modal, model and scenario files): opening a
 * document without printing anything, line numbers of nodes, typed reads of scalars and
 * vectors, unknown-key checks. Every failure fills the caller's fmb_error with the file, the
 * line, a "where" context and a message, and returns a non-OK status.
 */
#ifndef FLEXMB_YAML_READ_H
#define FLEXMB_YAML_READ_H

#include <libfyaml.h>

#include "flexmb/files.h"
#include "flexmb/flexmb.h"
#include "util/input_file.h"

typedef struct fmbi_yaml {
  const char *file; /* path for messages */
  fmb_error *err;
  struct fy_document *doc;
  void *user; /* the reader's own context (e.g. the model loader's modal-file cache) */
  char *text; /* the text the document was built from (fmbi_yaml_open_text), or NULL */
  const fmb_load_options *load; /* the load's overrides and modal share (NULL: none) */
} fmbi_yaml;

/* The largest YAML file a loader reads (the largest shipped one, a modal file, is 0.7 MB). */
#define FMB_YAML_MAX_BYTES FMB_INPUT_MAX_YAML

/* Open and parse path; the root must be a mapping. Syntax errors carry libfyaml's line. The
 * text is checked before libfyaml sees it: at most FMB_YAML_MAX_BYTES, UTF-8, only the
 * characters YAML allows (no NUL byte, no control character); a failure names the line and
 * the byte offset. The file must hold one document, and no tags, anchors or aliases (each
 * refused at its line). */
fmb_status fmbi_yaml_open(fmbi_yaml *y, const char *path, fmb_error *err, struct fy_node **root);
/* The same with the load options load (NULL: none) in y->load, its overrides applied. */
fmb_status fmbi_yaml_open_opts(fmbi_yaml *y, const char *path, const fmb_load_options *load,
                               fmb_error *err, struct fy_node **root);
/* The same from the file's text already read (text malloc'd, len bytes; y owns it from then
 * on: freed by fmbi_yaml_close, or here on failure); path names the file in messages. The
 * same checks of the text apply. */
fmb_status fmbi_yaml_open_text(fmbi_yaml *y, const char *path, char *text, size_t len,
                               fmb_error *err, struct fy_node **root);
void fmbi_yaml_close(fmbi_yaml *y);

/* Reads the document's root into obj, an object fmbi_yaml_load allocated. */
typedef fmb_status (*fmbi_yaml_read_fn)(const fmbi_yaml *y, struct fy_node *root, void *obj);
/* The frame of a loader: clear err (NULL: messages are dropped); refuse a NULL or too long
 * path ("no <what> given, or its path is too long"); open and parse it; allocate a zeroed
 * object of size bytes; fill it with read; close the document. On any failure the object is
 * given to destroy and NULL is returned. */
void *fmbi_yaml_load(const char *path, fmb_error *err, const char *what, size_t size,
                     fmbi_yaml_read_fn read, void (*destroy)(void *));
/* The same with the load options opt (NULL: none) in the reader's y->load. */
void *fmbi_yaml_load_opts(const char *path, const fmb_load_options *opt, fmb_error *err,
                          const char *what, size_t size, fmbi_yaml_read_fn read,
                          void (*destroy)(void *));

/* Record an error (status, line, where, printf-style message); returns status. */
fmb_status fmbi_yaml_fail(const fmbi_yaml *y, fmb_status status, int line, const char *where,
                          const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* 1-based line of a node: its own token for scalars, its first descendant scalar for
 * collections, fallback when it has none (empty collection or null value). */
int fmbi_yaml_line(struct fy_node *n, int fallback);

/* Kind of a node for messages: "a number", "a mapping", "a sequence", "a string", "null". */
const char *fmbi_yaml_kind(struct fy_node *n);
/* 1 if the node is absent or a YAML null (empty plain scalar, ~, null). */
int fmbi_yaml_is_null(struct fy_node *n);

/* Every key of map must be a scalar found in allowed (NULL-terminated); an unknown one is named
 * with the closest allowed key when it looks misspelt ("did you mean 'mass'?"). */
fmb_status fmbi_yaml_check_keys(const fmbi_yaml *y, struct fy_node *map, int map_line,
                                const char *where, const char *const *allowed);
/* Value of key in map (NULL if absent); *line gets the key's line. */
struct fy_node *fmbi_yaml_get(struct fy_node *map, const char *key, int *line);
/* Like fmbi_yaml_get, but a missing key is an error "missing required field 'key'". */
fmb_status fmbi_yaml_require(const fmbi_yaml *y, struct fy_node *map, int map_line,
                             const char *where, const char *key, struct fy_node **val, int *line);

/* Typed reads of a node; field names the value in messages (e.g. "mass", "p[2]"). */
/* Parse a plain finite decimal scalar without any reporting: 1 and *out on success, 0 for
 * anything else (the caller then calls fmbi_yaml_number for the exact message). */
int fmbi_yaml_number_quick(struct fy_node *n, double *out);
/* The same test on the text of a plain scalar (t, len): 1 and *out for a finite decimal. */
int fmbi_number_plain(const char *t, size_t len, double *out);
fmb_status fmbi_yaml_number(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                            const char *field, double *out);
/* |v| <= bound, else an error naming the field, its value, the bound and its unit (values
 * beyond the bounds of util/bounds.h overflow in the products they enter). */
fmb_status fmbi_yaml_bound(const fmbi_yaml *y, int line, const char *where, const char *field,
                           double v, double bound, const char *unit);
/* fmbi_yaml_number and fmbi_yaml_bound. */
fmb_status fmbi_yaml_number_bounded(const fmbi_yaml *y, struct fy_node *n, int line,
                                    const char *where, const char *field, double bound,
                                    const char *unit, double *out);
fmb_status fmbi_yaml_int(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field, long *out);
fmb_status fmbi_yaml_bool(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                          const char *field, int *out);
/* A scalar copied into buf (bufsz including the terminator; longer is an error). */
fmb_status fmbi_yaml_string(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                            const char *field, char *buf, size_t bufsz);
/* A scalar string of any length (a comment-like field that is checked, not kept). */
fmb_status fmbi_yaml_text(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                          const char *field);
/* A sequence of exactly n numbers. */
fmb_status fmbi_yaml_vec(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field, int count, double *out);
/* A sequence node; *count gets its length. */
fmb_status fmbi_yaml_seq(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field, int *count);
/* A mapping node. */
fmb_status fmbi_yaml_map(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                         const char *field);
/* Item i of a sequence (NULL if out of range). */
struct fy_node *fmbi_yaml_item(struct fy_node *seq, int i);

/* The load's overrides (y->load, flexmb/files.h) on an open document whose format takes them
 * (scenario, capture scenario, model); a path that does not fit the document is an error. */
fmb_status fmbi_overrides_apply(const fmbi_yaml *y, struct fy_node *root);

/* Check "format: <format>" and "version: 1" at the top of a document. */
fmb_status fmbi_yaml_header(const fmbi_yaml *y, struct fy_node *root, const char *format);

/* Directory part of path joined with rel (rel unchanged if absolute or path has no '/'). */
int fmbi_path_join_dir(const char *path, const char *rel, char *out, size_t outsz);

#endif /* FLEXMB_YAML_READ_H */
