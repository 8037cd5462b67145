/* The walker of field tables (yaml_fields.h). */
#include "io/yaml_fields.h"

#include <stdio.h>
#include <string.h>

#define FIELDS_MAX 64 /* the most keys a section has (a table with more is a programming error) */

int fmbi_fields_count(const fmbi_field *fields) {
  int n = 0;
  while (fields[n].key)
    n++;
  return n;
}

const fmbi_field *fmbi_fields_find(const fmbi_field *fields, const char *key) {
  for (; fields->key; fields++)
    if (!strcmp(fields->key, key))
      return fields;
  return NULL;
}

fmb_status fmbi_fields_check_keys(const fmbi_yaml *y, struct fy_node *map, int line,
                                  const char *where, const fmbi_field *fields) {
  const char *keys[FIELDS_MAX + 1];
  int n = 0;
  for (; fields[n].key && n < FIELDS_MAX; n++)
    keys[n] = fields[n].key;
  keys[n] = NULL;
  return fmbi_yaml_check_keys(y, map, line, where, keys);
}

/* A number's sign (> 0 or >= 0). */
static fmb_status check_sign(const fmbi_yaml *y, int line, const char *where, const fmbi_field *f,
                             const char *name, double v) {
  if ((f->flags & FMB_FIELD_POSITIVE) && !(v > 0))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be %s> 0, got %.17g", name,
                          f->flags & FMB_FIELD_FINITE ? "finite and " : "", v);
  if ((f->flags & FMB_FIELD_NONNEG) && !(v >= 0))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be >= 0, got %.17g", name, v);
  return FMB_OK;
}

/* A number's bounds and sign, at the key's line. */
static fmb_status check_number(const fmbi_yaml *y, int line, const char *where, const fmbi_field *f,
                               const char *name, double v) {
  const char *unit = f->unit ? f->unit : "";
  fmb_status st;
  if ((f->flags & FMB_FIELD_SIGN_FIRST) && (st = check_sign(y, line, where, f, name, v)))
    return st;
  if (f->flags & FMB_FIELD_RANGE) {
    if (!(v >= f->lo && v <= f->hi))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                            "%s = %.6g is out of its range [%g, %g]%s%s (%s)", name, v, f->lo,
                            f->hi, unit[0] ? " " : "", unit,
                            f->note ? f->note
                                    : "beyond it the values it enters overflow or lose their "
                                      "meaning");
  } else if (f->hi > 0 && (st = fmbi_yaml_bound(y, line, where, name, v, f->hi, unit))) {
    return st;
  }
  return check_sign(y, line, where, f, name, v);
}

static fmb_status read_int(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                           const fmbi_field *f, int *out) {
  long k;
  fmb_status st = fmbi_yaml_int(y, n, line, where, f->key, &k);
  if (st)
    return st;
  long lo = (long)f->lo, hi = (long)f->hi;
  if ((f->flags & FMB_FIELD_RANGE) && hi > 0 && (k < lo || k > hi))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be in [%ld, %ld], got %ld%s%s%s",
                          f->key, lo, hi, k, f->note ? " (" : "", f->note ? f->note : "",
                          f->note ? ")" : "");
  if ((f->flags & FMB_FIELD_RANGE) && k < lo)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be >= %ld, got %ld", f->key, lo,
                          k);
  *out = (int)k;
  return FMB_OK;
}

/* The enumeration f (ENUM or CHOICE) of node n, the value of a key at line: *out the index of
 * its name. */
static fmb_status read_enum(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                            const fmbi_field *f, int *out) {
  char buf[40] = "", list[200] = "";
  size_t size = f->size > 0 && (size_t)f->size < sizeof buf ? (size_t)f->size : sizeof buf;
  int use_or = (f->flags & FMB_FIELD_OR) != 0, got = !use_or || (f->flags & FMB_FIELD_GOT);
  fmb_status st = fmbi_yaml_string(y, n, line, where, f->key, buf, size);
  if (st && !(f->flags & FMB_FIELD_ANY))
    return st;
  for (int k = 0; !st && f->names[k]; k++)
    if (!strcmp(buf, f->names[k])) {
      *out = k;
      return FMB_OK;
    }
  for (int k = 0; f->names[k]; k++) {
    const char *sep = !k ? "" : use_or && !f->names[k + 1] ? " or " : ", ";
    snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", sep, f->names[k]);
  }
  if (!got)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be %s", f->key, list);
  return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be %s%s, got '%s'", f->key,
                        use_or ? "" : "one of ", list, buf);
}

fmb_status fmbi_field_read(const fmbi_yaml *y, struct fy_node *map, int line, const char *where,
                           const fmbi_field *f, void *dest, int *present) {
  int kline;
  struct fy_node *n = fmbi_yaml_get(map, f->key, &kline);
  if (present)
    *present = n != NULL;
  if (!n)
    return f->flags & FMB_FIELD_REQUIRED ? fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                                                          "missing required field '%s'", f->key)
                                         : FMB_OK;
  void *at = (char *)dest + f->offset;
  fmb_status st = FMB_OK;
  switch (f->type) {
  case FMB_FIELD_NUMBER:
    if (!(st = fmbi_yaml_number(y, n, kline, where, f->key, at)))
      st = check_number(y, kline, where, f, f->key, *(double *)at);
    break;
  case FMB_FIELD_VEC:
    st = fmbi_yaml_vec(y, n, kline, where, f->key, f->size, at);
    for (int k = 0; !st && k < f->size; k++) {
      char name[FMB_NAME_MAX + 16];
      snprintf(name, sizeof name, "%s[%d]", f->key, k);
      st = check_number(y, kline, where, f, name, ((double *)at)[k]);
    }
    break;
  case FMB_FIELD_INT:
    st = read_int(y, n, kline, where, f, at);
    break;
  case FMB_FIELD_BOOL:
    st = fmbi_yaml_bool(y, n, kline, where, f->key, at);
    break;
  case FMB_FIELD_STRING:
    st = fmbi_yaml_string(y, n, kline, where, f->key, at, (size_t)f->size);
    break;
  case FMB_FIELD_ENUM:
    st = read_enum(y, n, kline, where, f, at);
    break;
  case FMB_FIELD_SECTION:
  case FMB_FIELD_CHOICE:
    break;
  }
  return st;
}

fmb_status fmbi_fields_read_values(const fmbi_yaml *y, struct fy_node *map, int line,
                                   const char *where, const fmbi_field *fields, void *dest) {
  fmb_status st = FMB_OK;
  for (const fmbi_field *f = fields; !st && f->key; f++)
    if (f->type != FMB_FIELD_SECTION && f->type != FMB_FIELD_CHOICE)
      st = fmbi_field_read(y, map, line, where, f, dest, NULL);
  return st;
}

fmb_status fmbi_fields_read(const fmbi_yaml *y, struct fy_node *map, int line, const char *where,
                            const fmbi_field *fields, void *dest) {
  fmb_status st = fmbi_fields_check_keys(y, map, line, where, fields);
  return st ? st : fmbi_fields_read_values(y, map, line, where, fields, dest);
}

fmb_status fmbi_fields_read_key(const fmbi_yaml *y, struct fy_node *map, int line,
                                const char *where, const fmbi_field *fields, const char *key,
                                unsigned flags, void *dest) {
  const fmbi_field *f = fmbi_fields_find(fields, key);
  if (!f) /* a reader's table and its code disagree: a programming error */
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "internal: no field '%s' in the table",
                          key);
  fmbi_field g = *f;
  g.flags |= flags;
  return fmbi_field_read(y, map, line, where, &g, dest, NULL);
}

fmb_status fmbi_fields_choice(const fmbi_yaml *y, struct fy_node *map, int line, const char *where,
                              const fmbi_field *fields, const char *key, int *k, int *kline) {
  const fmbi_field *f = fmbi_fields_find(fields, key);
  int l = line;
  if (!f || f->type != FMB_FIELD_CHOICE) /* a reader's table and its code disagree */
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "internal: no choice '%s' in the table",
                          key);
  struct fy_node *n = fmbi_yaml_get(map, key, &l);
  *k = -1;
  if (kline)
    *kline = l;
  if (!n)
    return f->flags & FMB_FIELD_REQUIRED
               ? fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "missing required field '%s'", key)
               : FMB_OK;
  return read_enum(y, n, l, where, f, k);
}
