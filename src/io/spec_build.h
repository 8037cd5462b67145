/* Internal: what the model readers (model_file.c, urdf_model.c) share with the model descriptions
 * built in code (spec_build.c). */
#ifndef FLEXMB_IO_SPEC_BUILD_H
#define FLEXMB_IO_SPEC_BUILD_H

#include "flexmb/files.h"

/* The coordinate names of hinge h when its description names none: a free hinge's x, y, z,
 * alpha, beta, gamma followed by the digits of its child's name, a revolute hinge's q and a
 * prismatic one's s (a slide) followed by the digits of its own name (the whole name when it
 * has no digit); a fixed hinge has none. */
void fmbi_spec_default_coords(fmb_hinge_spec *h);

/* The name of a model whose description gives none: its file's name without folder and
 * extension, a control character made '_' (a model file without name:, a bare URDF file). */
void fmbi_spec_default_name(fmb_model_spec *spec, const char *path);

#endif
