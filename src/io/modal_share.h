/* The modal files a sweep's parent process read, shared with the workers it forks
 * (internal; the switch is fmb_modal_share_begin/end in flexmb/files.h). */
#ifndef FLEXMB_IO_MODAL_SHARE_H
#define FLEXMB_IO_MODAL_SHARE_H

#include "flexmb/flexmb.h"
#include "flexmb/files.h"

/* The parsed data of the file at path with the options opt (mirror_z ignored), one more
 * reference; NULL when none is held or the file changed since. */
fmb_modal *fmbi_modal_shared(const char *path, const fmb_modal_load_options *opt);
/* Hold the unmirrored data m parsed from path with opt (while sharing is on). */
void fmbi_modal_share_keep(const char *path, const fmb_modal_load_options *opt, fmb_modal *m);

#endif
