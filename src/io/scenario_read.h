/*
 * Internal: the parts of a scenario file that the capture scenarios (capture_file.c) share
 * with the scenarios: the model: field and the keys of initial: (read by scenario_file.c), the
 * initial state made from them and the reader's warnings (scenario_state.c).
 */
#ifndef FLEXMB_SCENARIO_READ_H
#define FLEXMB_SCENARIO_READ_H

#include <stddef.h>

#include "io/yaml_read.h"
#include "io/yaml_fields.h"
#include "util/errors.h"

/* The `prescribed:` section (scenario_prescribed.c) into sc->prescribed, sc->presc_accel;
 * after initial: and inputs:. fmbi_scenario_free_prescribed releases them. */
struct fmb_scenario;
fmb_status fmbi_scenario_read_prescribed(const fmbi_yaml *y, struct fy_node *map, int line,
                                         struct fmb_scenario *sc);
void fmbi_scenario_free_prescribed(struct fmb_scenario *sc);

/* The required "model:" field of root, a path relative to the scenario's directory, joined
 * into path (pathsz bytes) and checked to open; *line gets the field's line. */
fmb_status fmbi_scenario_model_path(const fmbi_yaml *y, struct fy_node *root, char *path,
                                    size_t pathsz, int *line);

/* A key of "initial:": a coordinate of m or 'd' + a coordinate (its rate), either with the
 * suffix "_deg" for a value in degrees. name gets the key without the suffix (namesz at least
 * the key's size), *rate and *deg what the key says. Returns the coordinate's index, -1 if the
 * key names no coordinate or rate. */
int fmbi_scenario_initial_coord(const fmb_model *m, const char *key, char *name, size_t namesz,
                                int *rate, int *deg);

/* The initial values of a quaternion-hinge model are gathered in a buffer of
 * 2 ny + nstate values (fmbi_scenario_initial_size) with a flag per value: slot rate * ny + iy
 * for a key of fmbi_scenario_initial_coord (the paper's form, Euler angles and their rates),
 * 2 ny + k for a state entry k named directly (quat1_w ... quat1_z, omega1_x ...; -1 from
 * fmbi_scenario_initial_direct if name is none of those). fmbi_scenario_initial_finish makes
 * the state: Euler angles become the quaternion, their rates omega (eq. 18); a quaternion
 * given directly needs its four components and no angle of the same hinge, and is
 * normalized. FMB_ERR_INPUT with the reason in msg otherwise. */
int fmbi_scenario_initial_size(const fmb_model *m);
int fmbi_scenario_initial_direct(const fmb_model *m, const char *name);
int fmbi_scenario_initial_finish(const fmb_model *m, const double *buf, const char *set,
                                 double *state0, char *msg, size_t msgsz);

/* A warning (status FMB_OK, file, line, where, message) appended to *list (*n entries,
 * grown as needed; a warning that cannot be stored for want of memory is dropped). */
void fmbi_scenario_warn(fmb_error **list, int *n, const char *file, int line, const char *where,
                        const char *fmt, ...) FMB_PRINTF(6, 7);

/* What a coordinate of m measures: a length (m), an angle (rad) or a modal amplitude. */
typedef enum { FMB_COORD_LENGTH, FMB_COORD_ANGLE, FMB_COORD_MODAL } fmbi_coord_kind;
fmbi_coord_kind fmbi_scenario_coord_kind(const fmb_model *m, int iy);

/* The entries of root's "initial:" into state0 ([y; ẏ] of m): each key a coordinate or a rate
 * (fmbi_scenario_initial_coord), given once, its value bounded (util/bounds.h) in the key's
 * unit, '_deg' only on angles; an unknown key is named with the closest coordinate. An angle
 * above 2 pi in radians is stored and warned about (a warning into *warnings, *n_warnings).
 * Without initial: the zero configuration (a quaternion hinge at the identity). */
fmb_status fmbi_scenario_read_initial(const fmbi_yaml *y, const fmb_model *m, struct fy_node *root,
                                      double *state0, fmb_error **warnings, int *n_warnings);

/* The field table of a scenario's top level (the keys --set may name there). */
const fmbi_field *fmbi_scenario_fields(void);

#endif /* FLEXMB_SCENARIO_READ_H */
