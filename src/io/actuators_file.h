/* The model file's actuators: section (actuators_file.c). */
#ifndef FLEXMB_IO_ACTUATORS_FILE_H
#define FLEXMB_IO_ACTUATORS_FILE_H

#include "flexmb/flexmb.h"
#include "io/yaml_fields.h"

/* The section's tables, NULL-terminated, its top first (for the dictionaries and docs). */
const fmbi_field *const *fmbi_actuators_tables(void);

/* The actuators: section of root, if any, into spec: each wheel added as a rotor body on a
 * revolute hinge of its body and an actuator (fmb_model_spec_add_wheel). */
fmb_status fmbi_actuators_read(const fmbi_yaml *y, struct fy_node *root, fmb_model_spec *spec);

/* The scenario's actuators: section, if any (after the model): a mapping of actuator names to
 * commands, numbers held from the start, into sc->act_command (a wheel's motor torque, N m);
 * an unknown name with the closest actuator's. */
struct fmb_scenario;
fmb_status fmbi_scenario_read_actuators(const fmbi_yaml *y, struct fy_node *root,
                                        struct fmb_scenario *sc);

#endif
