/* Modal files read once for the worker processes a process forks (flexmb sweep): while
 * sharing is on, a modal file that a model load parses stays in memory, and a later load in
 * this process, or in a child forked from it, takes the parsed data instead of parsing the
 * file again. A file is the same file only with the same device, inode, size and
 * modification time as when it was read, and the same load options that shape the parsed
 * data (modes kept, normalization); anything else is parsed as usual. The data are the very
 * numbers a parse gives (they are a parse's result), so a run is the same bit for bit. */
#include <string.h>
#include <sys/stat.h>

#include "flexmb/files.h"
#include "io/modal_share.h"

#define SHARE_MAX 32

typedef struct shared_modal {
  dev_t dev;
  ino_t ino;
  off_t size;
  struct timespec mtime;
  fmb_modal_load_options opt; /* mirror_z is 0: the data are unmirrored */
  fmb_modal *m;               /* one reference held by the table */
} shared_modal;

static struct {
  int on, n;
  shared_modal e[SHARE_MAX];
} share;

void fmb_modal_share_begin(void) {
  share.on = 1;
}

void fmb_modal_share_end(void) {
  for (int i = 0; i < share.n; i++)
    fmb_modal_free(share.e[i].m);
  memset(&share, 0, sizeof share);
}

static int same_key(const shared_modal *e, const struct stat *s, const fmb_modal_load_options *o) {
  return e->dev == s->st_dev && e->ino == s->st_ino && e->size == s->st_size &&
         e->mtime.tv_sec == s->st_mtim.tv_sec && e->mtime.tv_nsec == s->st_mtim.tv_nsec &&
         e->opt.n_modes == o->n_modes && e->opt.normalize == o->normalize &&
         e->opt.norm_tol == o->norm_tol;
}

fmb_modal *fmbi_modal_shared(const char *path, const fmb_modal_load_options *opt) {
  struct stat s;
  if (share.n == 0 || stat(path, &s) != 0)
    return NULL;
  for (int i = 0; i < share.n; i++)
    if (same_key(&share.e[i], &s, opt))
      return fmb_modal_ref(share.e[i].m);
  return NULL;
}

void fmbi_modal_share_keep(const char *path, const fmb_modal_load_options *opt, fmb_modal *m) {
  struct stat s;
  if (!share.on || share.n == SHARE_MAX || !m || stat(path, &s) != 0)
    return;
  shared_modal *e = &share.e[share.n++];
  e->dev = s.st_dev, e->ino = s.st_ino, e->size = s.st_size, e->mtime = s.st_mtim;
  e->opt = *opt;
  e->opt.mirror_z = 0;
  e->m = fmb_modal_ref(m);
}
