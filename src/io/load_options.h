/* Internal: what a loaded scenario keeps of its load options (flexmb/files.h), so that a
 * later reader of the same files (its mission) and its run's summary see the same overrides
 * and modal share. */
#ifndef FLEXMB_IO_LOAD_OPTIONS_H
#define FLEXMB_IO_LOAD_OPTIONS_H

#include "flexmb/files.h"

/* A copy of the set o (its overrides and where each went); an empty set for NULL; NULL when
 * out of memory. */
fmb_overrides *fmbi_overrides_copy(const fmb_overrides *o);
/* One more use of share (returned; NULL stays NULL), released by fmb_modal_share_free. */
fmb_modal_share *fmbi_modal_share_hold(fmb_modal_share *share);
/* *keep: a copy of opt's overrides (NULL when it has none) and a use of its share; 0, or -1
 * when out of memory (*keep then holds nothing). */
int fmbi_load_options_keep(fmb_load_options *keep, const fmb_load_options *opt);
/* Release what fmbi_load_options_keep kept. */
void fmbi_load_options_release(fmb_load_options *keep);

#endif
