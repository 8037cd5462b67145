/* Modal files parsed once for many loads (fmb_modal_share, flexmb/files.h): a modal file that
 * a model load given the share parses stays in it, and a later load given the same share, in
 * this process or in a child forked from it (a sweep's workers), takes the parsed data
 * instead of parsing the file again. A file is the same file only with the same device,
 * inode, size and modification time as when it was read, and the same load options that
 * shape the parsed data (modes kept, normalization); anything else is parsed as usual. The
 * data are the very numbers a parse gives (they are a parse's result), so a run is the same
 * bit for bit. The share counts its users (its maker, and each scenario loaded with it), and
 * its data go with the last. */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/load_options.h"
#include "io/modal_share.h"

#define SHARE_MAX 32

typedef struct shared_modal {
  dev_t dev;
  ino_t ino;
  off_t size;
  struct timespec mtime;
  fmb_modal_load_options opt; /* mirror_z is 0: the data are unmirrored */
  fmb_modal *m;               /* one reference held by the share */
} shared_modal;

struct fmb_modal_share {
  int users; /* fmb_modal_share_new's caller and each holder (fmbi_modal_share_hold) */
  int n;
  shared_modal e[SHARE_MAX];
};

fmb_modal_share *fmb_modal_share_new(void) {
  fmb_modal_share *s = calloc(1, sizeof *s);
  if (s)
    s->users = 1;
  return s;
}

fmb_modal_share *fmbi_modal_share_hold(fmb_modal_share *share) {
  if (share)
    share->users++;
  return share;
}

void fmb_modal_share_free(fmb_modal_share *share) {
  if (!share || --share->users > 0)
    return;
  for (int i = 0; i < share->n; i++)
    fmb_modal_free(share->e[i].m);
  free(share);
}

int fmb_modal_share_count(const fmb_modal_share *share) {
  return share ? share->n : 0;
}

static int same_key(const shared_modal *e, const struct stat *s, const fmb_modal_load_options *o) {
  return e->dev == s->st_dev && e->ino == s->st_ino && e->size == s->st_size &&
         e->mtime.tv_sec == s->st_mtim.tv_sec && e->mtime.tv_nsec == s->st_mtim.tv_nsec &&
         e->opt.n_modes == o->n_modes && e->opt.normalize == o->normalize &&
         e->opt.norm_tol == o->norm_tol;
}

fmb_modal *fmbi_modal_shared(const fmb_modal_share *share, const char *path,
                             const fmb_modal_load_options *opt) {
  struct stat s;
  if (!share || share->n == 0 || stat(path, &s) != 0)
    return NULL;
  for (int i = 0; i < share->n; i++)
    if (same_key(&share->e[i], &s, opt))
      return fmb_modal_ref(share->e[i].m);
  return NULL;
}

void fmbi_modal_share_keep(fmb_modal_share *share, const char *path,
                           const fmb_modal_load_options *opt, fmb_modal *m) {
  struct stat s;
  if (!share || share->n == SHARE_MAX || !m || stat(path, &s) != 0)
    return;
  shared_modal *e = &share->e[share->n++];
  e->dev = s.st_dev, e->ino = s.st_ino, e->size = s.st_size, e->mtime = s.st_mtim;
  e->opt = *opt;
  e->opt.mirror_z = 0;
  e->m = fmb_modal_ref(m);
}
