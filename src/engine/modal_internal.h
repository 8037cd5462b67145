/* The modal data type's internals (modal.c, modal_check.c): the transforms a load applies and
 * the judgement of the data, shared by the reader (src/io/modal_file.c) and the compiler
 * (src/compiler/compile_modal.c). */
#ifndef FLEXMB_ENGINE_MODAL_INTERNAL_H
#define FLEXMB_ENGINE_MODAL_INTERNAL_H

#include "flexmb/flexmb.h"

/* The transforms of a load (modal.c): a copy with the first k modes (k <= m->n_modes); mode i of
 * every block scaled by c; the mirror through the plane z = 0 (positions and translations flip
 * z, rotations, axial vectors, flip x and y). */
fmb_modal *fmbi_modal_truncate(const fmb_modal *m, int k);
void fmbi_modal_scale_mode(fmb_modal *m, int i, double c);
void fmbi_modal_mirror_z(fmb_modal *m);
/* the geometric-stiffness block alone through z = 0 (a part of fmbi_modal_mirror_z) */
void fmbi_modal_mirror_geometric(fmb_modal *m);
/* 1 when every matrix of the geometric-stiffness block (if any) is finite */
int fmbi_modal_geometric_finite(const fmb_modal *m);

/* The judgement of modal data (modal_check.c), for a body of a spec (spec and body given: the
 * messages name the body, the model file and the lines of its modal: field and of its
 * frequency and damping overrides) or for nobody (NULL, NULL: fmb_modal_check). Data read
 * from a file are located at their own line there. */
/* the data themselves: nodes, masses, shapes, frequencies, damping ratios, hinge and
 * attachment points and their matrices */
fmb_status fmbi_modal_judge(const fmb_modal *md, const fmb_model_spec *spec,
                            const fmb_body_spec *body, fmb_error *err);
/* their use as a body: the hinge point at the floating-frame origin (conventions §3) */
fmb_status fmbi_modal_judge_frame(const fmb_modal *md, const fmb_model_spec *spec,
                                  const fmb_body_spec *body, fmb_error *err);

#endif
