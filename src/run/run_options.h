/* The computational path of a run (internal). */
#ifndef FLEXMB_RUN_RUN_OPTIONS_H
#define FLEXMB_RUN_RUN_OPTIONS_H

#include "flexmb/flexmb.h"

/* The scenario's options with the run options' solver and assembly applied. A solver chosen
 * without an assembly asks for a path that solves Z, so the articulated default (which forms
 * no Z) gives way to the composite assembly. */
struct fmb_run_options;
fmb_options fmbi_run_path(const fmb_options *scenario, const struct fmb_run_options *ro);

#endif
