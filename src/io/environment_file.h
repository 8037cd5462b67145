/* The `environment:` section of a scenario file (environment_file.c). */
#ifndef FLEXMB_IO_ENVIRONMENT_FILE_H
#define FLEXMB_IO_ENVIRONMENT_FILE_H

#include "flexmb/flexmb.h"
#include "io/yaml_fields.h"
#include "io/yaml_read.h"

/* The section (a mapping at line) into opt: orbit.mean_motion into opt->orbit_mean_motion;
 * unknown keys are located errors with the closest key. */
fmb_status fmbi_environment_read(const fmbi_yaml *y, struct fy_node *map, int line,
                                 fmb_options *opt);
/* Its field tables (the section, then orbit:), NULL-terminated. */
const fmbi_field *const *fmbi_environment_tables(void);

#endif
