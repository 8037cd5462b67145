/*
 * Field tables: the keys of one section of a YAML file (a mapping), each with its type, the
 * offset of its value in the reader's destination struct, whether it is required, its bounds,
 * its unit and one line of documentation, read by one walker (fmbi_fields_read).
 *
 * A table is the one place a key is written: the walker's unknown-key check ("did you mean")
 * lists the table's keys; tests/io/test_yaml_fields.c checks that the fuzz dictionaries
 * (tests/fuzz/ *.dict) and the formats' documents (docs/file_formats.md, missions.md,
 * fe_modal.md) name every key; fmbi_fields_find answers whether a key belongs to a section
 * (the --set overrides go into the document before the reader, whose keys check refuses a
 * path the table does not know).
 *
 * The walker only parses: a value of the right type within the bounds that keep it finite in
 * what it enters. What a value means physically is judged by the model compiler.
 */
#ifndef FLEXMB_YAML_FIELDS_H
#define FLEXMB_YAML_FIELDS_H

#include <stddef.h>

#include "io/yaml_read.h"

typedef enum fmbi_field_type {
  FMB_FIELD_NUMBER,  /* double */
  FMB_FIELD_VEC,     /* double[size] */
  FMB_FIELD_INT,     /* int, a whole number */
  FMB_FIELD_BOOL,    /* int, 0 or 1 */
  FMB_FIELD_STRING,  /* char[size] */
  FMB_FIELD_ENUM,    /* int (or an enum of the same size), the index of the value in names */
  FMB_FIELD_SECTION, /* read by the reader's own code: the walker only knows the key */
  FMB_FIELD_CHOICE,  /* an enumeration the reader reads (fmbi_fields_choice) and maps to its
                        own values: the walker knows the key and the names */
} fmbi_field_type;

/* Flags of a field. */
enum {
  FMB_FIELD_REQUIRED = 1,    /* absent: "missing required field 'key'" */
  FMB_FIELD_POSITIVE = 2,    /* numbers: > 0 */
  FMB_FIELD_NONNEG = 4,      /* numbers: >= 0 */
  FMB_FIELD_RANGE = 8,       /* numbers: lo <= v <= hi (else hi, when > 0, bounds |v|) */
  FMB_FIELD_FINITE = 16,     /* with POSITIVE: the message says "finite and > 0" */
  FMB_FIELD_SIGN_FIRST = 32, /* the sign is judged before the bound (else after it) */
  /* Enumerations: a value that is none of the names is "key must be one of a, b, got 'x'";
   * with OR "key must be a, b or c", with OR and GOT "key must be a, b or c, got 'x'"; with
   * ANY a value that is not a string of the size either gets the same message. */
  FMB_FIELD_OR = 64,
  FMB_FIELD_GOT = 128,
  FMB_FIELD_ANY = 256,
};

typedef struct fmbi_field {
  const char *key;
  fmbi_field_type type;
  size_t offset; /* of the value in the destination struct */
  unsigned flags;
  double lo, hi; /* numbers: |v| <= hi (hi > 0), or lo..hi with FMB_FIELD_RANGE; ints: lo..hi
                    (hi 0: no upper bound) */
  const char *unit;
  int size; /* VEC: the number of values; STRING: the buffer's size; ENUM, CHOICE: the size of
               the value read (its length + 1; 0: 40) */
  const char *const *names; /* ENUM: the values, NULL-terminated */
  const char *note;         /* appended to a range message: why the range */
  const char *doc;          /* one line for the docs */
} fmbi_field;

/* Table entries: the typed fields of struct T (m: the member, flags FMB_FIELD_*), a section
 * the reader reads by hand, and the end of a table. */
#define FMB_NUMBER(T, key, m, flags, hi, unit, doc)                                                \
  { key, FMB_FIELD_NUMBER, offsetof(T, m), flags, 0, hi, unit, 0, NULL, NULL, doc }
#define FMB_RANGE(T, key, m, flags, lo, hi, unit, doc)                                             \
  {                                                                                                \
    key, FMB_FIELD_NUMBER, offsetof(T, m), (flags) | FMB_FIELD_RANGE, lo, hi, unit, 0, NULL, NULL, \
        doc                                                                                        \
  }
#define FMB_VEC(T, key, m, flags, n, hi, unit, doc)                                                \
  { key, FMB_FIELD_VEC, offsetof(T, m), flags, 0, hi, unit, n, NULL, NULL, doc }
#define FMB_INT(T, key, m, flags, lo, hi, note, doc)                                               \
  {                                                                                                \
    key, FMB_FIELD_INT, offsetof(T, m), (flags) | FMB_FIELD_RANGE, lo, hi, NULL, 0, NULL, note,    \
        doc                                                                                        \
  }
#define FMB_BOOL(T, key, m, flags, doc)                                                            \
  { key, FMB_FIELD_BOOL, offsetof(T, m), flags, 0, 0, NULL, 0, NULL, NULL, doc }
#define FMB_STRING(T, key, m, flags, doc)                                                          \
  {                                                                                                \
    key, FMB_FIELD_STRING, offsetof(T, m), flags, 0, 0, NULL, (int)sizeof(((T *)0)->m), NULL,      \
        NULL, doc                                                                                  \
  }
#define FMB_ENUM(T, key, m, flags, names, doc)                                                     \
  { key, FMB_FIELD_ENUM, offsetof(T, m), flags, 0, 0, NULL, 0, names, NULL, doc }
#define FMB_CHOICE(key, flags, names, size, doc)                                                   \
  { key, FMB_FIELD_CHOICE, 0, flags, 0, 0, NULL, size, names, NULL, doc }
#define FMB_SECTION(key, doc)                                                                      \
  { key, FMB_FIELD_SECTION, 0, 0, 0, 0, NULL, 0, NULL, NULL, doc }
#define FMB_FIELDS_END                                                                             \
  { NULL, FMB_FIELD_SECTION, 0, 0, 0, 0, NULL, 0, NULL, NULL, NULL }

/* Every key of map (a mapping at line) must be in fields (ended by a field with key NULL):
 * else "unknown field 'x' (did you mean 'y'? expected one of: ...)". */
fmb_status fmbi_fields_check_keys(const fmbi_yaml *y, struct fy_node *map, int line,
                                  const char *where, const fmbi_field *fields);

/* The keys check, then every field that is not a SECTION, in the table's order, into dest: a
 * field that is absent is left as it is (the reader sets defaults first) or, required, is an
 * error at the mapping's line. */
fmb_status fmbi_fields_read(const fmbi_yaml *y, struct fy_node *map, int line, const char *where,
                            const fmbi_field *fields, void *dest);

/* The same without the keys check (the reader checked them, or reads a section in parts). */
fmb_status fmbi_fields_read_values(const fmbi_yaml *y, struct fy_node *map, int line,
                                   const char *where, const fmbi_field *fields, void *dest);

/* The field named key of fields (it must be there) into dest; flags are added to the
 * field's (FMB_FIELD_REQUIRED: a key the section needs in this case). */
fmb_status fmbi_fields_read_key(const fmbi_yaml *y, struct fy_node *map, int line,
                                const char *where, const fmbi_field *fields, const char *key,
                                unsigned flags, void *dest);

/* One field of map into dest; *present (may be NULL) says whether it was there. */
fmb_status fmbi_field_read(const fmbi_yaml *y, struct fy_node *map, int line, const char *where,
                           const fmbi_field *f, void *dest, int *present);

/* The choice named key of fields (it must be there, an FMB_FIELD_CHOICE) in map: *k the index
 * of its value among the field's names, -1 when it is absent (an error at line when it is
 * required); *kline (may be NULL) gets the key's line. */
fmb_status fmbi_fields_choice(const fmbi_yaml *y, struct fy_node *map, int line, const char *where,
                              const fmbi_field *fields, const char *key, int *k, int *kline);

/* The field named key in fields, or NULL. */
const fmbi_field *fmbi_fields_find(const fmbi_field *fields, const char *key);

/* The number of fields of a table. */
int fmbi_fields_count(const fmbi_field *fields);

/* The tables of the readers of this folder, each list NULL-terminated with the top level first
 * (model_file.c, scenario_file.c, scenario_prescribed.c); the mission and capture readers have
 * theirs in their own folders' headers. */
const fmbi_field *const *fmbi_model_tables(void);
const fmbi_field *const *fmbi_scenario_tables(void);
const fmbi_field *const *fmbi_prescribed_tables(void); /* scenario_prescribed.c */
const fmbi_field *const *fmbi_modal_tables(void);      /* modal_file.c */

#endif /* FLEXMB_YAML_FIELDS_H */
