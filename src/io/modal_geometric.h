/* The geometric-stiffness block of modal files (internal; see modal_geometric.c). */
#ifndef FLEXMB_MODAL_GEOMETRIC_H
#define FLEXMB_MODAL_GEOMETRIC_H

#include <stdio.h>

#include "engine/modal_internal.h"
#include "flexmb/files.h"
#include "io/yaml_read.h"

/* the keys of the inertial load cases, in the order of fmb_modal.kg */
extern const char *const fmbi_modal_kg_names[FMB_MODAL_KG_INERTIAL];
/* The unit forces of an attachment point (NULL-terminated: the keys of its entry). */
extern const char *const fmbi_modal_force_names[4];

/* The optional `geometric_stiffness` mapping of root into m (after the attachments). */
fmb_status fmbi_modal_read_geometric(const fmbi_yaml *y, struct fy_node *root, fmb_modal *m);
/* The block of m, if it has one, with the writer's number format num. */
void fmbi_modal_write_geometric(FILE *fp, const fmb_modal *m, void (*num)(FILE *, double));
/* Its transforms and checks are the type's (engine/modal_internal.h). */

#endif
