/* Gmsh under guard (docs/fe_modal.md §11, "Sources"; docs/reliability.md, "Gmsh scripts"):
 * the mesh source is checked before Gmsh sees it (gmsh_script.c), and Gmsh runs in a child
 * process with a memory, a CPU time and a wall time cap, no program it may start and no file it
 * may write (gmsh_sandbox.c); the parent reads the mesh back through a pipe. */
#ifndef FLEXMB_FE_GMSH_SANDBOX_H
#define FLEXMB_FE_GMSH_SANDBOX_H

#include "flexmb/error.h"

struct fe_structure; /* structure.h */
struct fe_mesh;

#define FE_MAX_NODES 4e6 /* the most nodes a mesh may have: the plate tool's rule (fe_modes.c) */

/* The source before Gmsh: a regular file of at most FMB_INPUT_MAX_MESH bytes; a msh: source a
 * Gmsh mesh (.msh, beginning with $MeshFormat), a step: source a STEP file (.step or .stp,
 * beginning with ISO-10303-21); a geo: script and every file it includes or merges read and
 * refused at the line (file:line) of a command that would end the process, run a program,
 * write a file or wait (Exit, Abort, SystemCall, NonBlockingSystemCall, OnelabRun, ...), or of
 * an Include or a Merge of a file outside the script's folder or named by an expression. */
fmb_status fe_gmsh_check_source(const struct fe_structure *s, fmb_error *err);

/* The child's word to the parent once the model is open: the mesh's estimated node count. */
typedef void (*fe_gmsh_report_fn)(void *ctx, double nodes);

/* The work of the child (gmsh_mesh.c): open the source, estimate the nodes (refusing more
 * than FE_MAX_NODES), report, mesh, read the mesh into m. In the calling process. */
fmb_status fe_gmsh_mesh_here(const struct fe_structure *s, struct fe_mesh *m,
                             fe_gmsh_report_fn report, void *ctx, fmb_error *err);

/* fe_gmsh_mesh_here in a child process under the caps; its mesh or its error, or the error
 * that says how it ended without one (the script's Exit, a cap, a crash). */
fmb_status fe_gmsh_sandboxed(const struct fe_structure *s, struct fe_mesh *m, fmb_error *err);

#endif
