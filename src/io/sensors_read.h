/* The reader of a scenario's `sensors:` and `controller:` sections (sensors_file.c). */
#ifndef FLEXMB_IO_SENSORS_READ_H
#define FLEXMB_IO_SENSORS_READ_H

#include "flexmb/sensors.h"
#include "io/yaml_fields.h"

/* The two sections of root into *out (NULL when neither is there; else allocated, the
 * caller's to free, also when the read fails), bodies and coordinates resolved on m. */
fmb_status fmbi_sensors_read(const fmbi_yaml *y, struct fy_node *root, const fmb_model *m,
                             fmb_gnc_spec **out);
/* Their field tables, NULL-terminated (the top of sensors: first). */
const fmbi_field *const *fmbi_sensors_tables(void);

#endif
