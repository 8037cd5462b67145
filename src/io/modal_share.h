/* Internal: the model loader's side of a modal share (fmb_modal_share, flexmb/files.h). */
#ifndef FLEXMB_IO_MODAL_SHARE_H
#define FLEXMB_IO_MODAL_SHARE_H

#include "flexmb/flexmb.h"
#include "flexmb/files.h"

/* The parsed data of the file at path with the options opt (mirror_z ignored) that share
 * holds, one more reference; NULL when it holds none (share NULL) or the file changed. */
fmb_modal *fmbi_modal_shared(const fmb_modal_share *share, const char *path,
                             const fmb_modal_load_options *opt);
/* Keep in share (NULL: nothing) the unmirrored data m parsed from path with opt. */
void fmbi_modal_share_keep(fmb_modal_share *share, const char *path,
                           const fmb_modal_load_options *opt, fmb_modal *m);

#endif
