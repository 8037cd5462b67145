/* The mesh source checked before Gmsh sees it (gmsh_sandbox.h). A .geo script is read token by
 * token (comments and strings skipped) with the files it includes or merges; a command that
 * would end the process, start a program, write a file or wait is refused at its line. The
 * child process Gmsh runs in is the real guard (gmsh_sandbox.c): this scan says early, and at
 * the line, what the sandbox would stop anyway. */
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "gmsh_sandbox.h"
#include "structure.h"
#include "util/input_file.h"

#define SCAN_DEPTH 16  /* Include nesting */
#define SCAN_FILES 256 /* files read in all */

typedef struct scan {
  const fe_structure *s;
  fmb_error *err;
  char root[PATH_MAX]; /* the top script's folder, resolved */
  int n_files;
} scan;

/* The commands refused, and what each would do */
static const struct {
  const char *word, *does;
} refused[] = {
    {"Exit", "ends the process that runs Gmsh"},
    {"Abort", "ends the process that runs Gmsh"},
    {"SystemCall", "runs a shell command"},
    {"NonBlockingSystemCall", "runs a shell command"},
    {"OnelabRun", "runs another program"},
    {"SendToServer", "talks to another program"},
    {"CreateDir", "creates a folder"},
    {"Save", "writes a file"},
    {"Print", "writes a file"},
    {"Sleep", "waits"},
};

static const char *source_of(const scan *sc, char *buf, size_t n) {
  snprintf(buf, n, " (the geo: source of %.500s:%d)", sc->s->file, sc->s->mesh_line);
  return buf;
}

static fmb_status refuse(const scan *sc, const char *file, int line, const char *where,
                         const char *fmt, ...) FMB_PRINTF(5, 6);
static fmb_status refuse(const scan *sc, const char *file, int line, const char *where,
                         const char *fmt, ...) {
  char msg[sizeof sc->err->msg], src[600];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  fmb_errorf(sc->err, FMB_ERR_INPUT, file, line, where, "%s%s", msg,
             source_of(sc, src, sizeof src));
  return FMB_ERR_INPUT;
}

/* The folder of path into dir ("." for a bare name) */
static void dir_of(const char *path, char *dir, size_t n) {
  const char *slash = strrchr(path, '/');
  if (!slash)
    snprintf(dir, n, ".");
  else if (slash == path)
    snprintf(dir, n, "/");
  else
    snprintf(dir, n, "%.*s", (int)(slash - path), path);
}

/* A file Gmsh reads as data, not through its script parser (by its name, as Gmsh decides) */
static int data_file(const char *path) {
  static const char *const ext[] = {".msh", ".step", ".stp", ".iges", ".igs", ".brep",
                                    ".stl", ".vtk",  ".unv", ".med",  ".mesh"};
  size_t n = strlen(path);
  for (size_t k = 0; k < sizeof ext / sizeof ext[0]; k++) {
    size_t e = strlen(ext[k]);
    if (n > e && strcasecmp(path + n - e, ext[k]) == 0)
      return 1;
  }
  return 0;
}

static fmb_status scan_file(scan *sc, const char *path, int depth);

/* An Include or a Merge of name (a string of the script at file:line) */
static fmb_status check_included(scan *sc, const char *file, int line, const char *cmd,
                                 const char *name, int depth) {
  char dir[PATH_MAX], full[PATH_MAX * 2], real[PATH_MAX];
  dir_of(file, dir, sizeof dir);
  if (name[0] == '/')
    snprintf(full, sizeof full, "%s", name);
  else
    snprintf(full, sizeof full, "%s/%s", dir, name);
  char what[PATH_MAX * 2 + 64];
  snprintf(what, sizeof what, "the file '%s' of %s", full, cmd);
  if (fmbi_input_check(full, FMB_INPUT_MAX_MESH, what, sc->err)) {
    char src[600];
    fmbi_input_locate(sc->err, file, line, cmd);
    fmb_error_append(sc->err, "%s", source_of(sc, src, sizeof src));
    return sc->err->status;
  }
  size_t rl = strlen(sc->root);
  if (!realpath(full, real) || strncmp(real, sc->root, rl) != 0 ||
      (real[rl] != '/' && sc->root[rl - 1] != '/'))
    return refuse(sc, file, line, cmd,
                  "%s '%s' names a file outside the script's folder: flexmb reads a script's "
                  "files from its own folder (and below) only",
                  cmd, name);
  if (data_file(real))
    return FMB_OK;
  if (depth + 1 >= SCAN_DEPTH)
    return refuse(sc, file, line, cmd,
                  "%s '%s' nests files deeper than %d (a file that includes itself?)", cmd, name,
                  SCAN_DEPTH);
  return scan_file(sc, real, depth + 1);
}

/* The next token after *i that is not blank or a comment: its first character (0 at the end) */
static char peek(const char *t, size_t n, size_t i) {
  while (i < n && (t[i] == ' ' || t[i] == '\t' || t[i] == '\r' || t[i] == '\n' || t[i] == '('))
    i++;
  return i < n ? t[i] : 0;
}

static int word_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.';
}

static fmb_status scan_text(scan *sc, const char *file, const char *t, size_t n, int depth) {
  int line = 1, depth_paren = 0;
  int printf_at = 0;           /* line of a Printf in the current statement, 0 if none */
  const char *file_cmd = NULL; /* an Include or a Merge waiting for its file name */
  for (size_t i = 0; i < n;) {
    char c = t[i];
    if (c == '\n') {
      line++, i++;
    } else if (c == '/' && i + 1 < n && t[i + 1] == '/') {
      while (i < n && t[i] != '\n')
        i++;
    } else if (c == '/' && i + 1 < n && t[i + 1] == '*') {
      for (i += 2; i < n && !(t[i] == '*' && i + 1 < n && t[i + 1] == '/'); i++)
        line += t[i] == '\n';
      i += 2;
    } else if (c == '"') {
      char name[PATH_MAX];
      size_t k = 0;
      int start = line;
      for (i++; i < n && t[i] != '"'; i++) {
        if (t[i] == '\\' && i + 1 < n)
          i++;
        line += t[i] == '\n';
        if (k + 1 < sizeof name)
          name[k++] = t[i];
      }
      i++;
      name[k] = '\0';
      if (file_cmd) {
        const char *cmd = file_cmd;
        file_cmd = NULL;
        fmb_status st = check_included(sc, file, start, cmd, name, depth);
        if (st)
          return st;
      }
    } else if (word_char(c) && !(c >= '0' && c <= '9')) {
      size_t b = i;
      while (i < n && word_char(t[i]))
        i++;
      char w[128];
      snprintf(w, sizeof w, "%.*s", (int)(i - b), t + b);
      if (file_cmd)
        return refuse(sc, file, line, file_cmd,
                      "%s takes a file name in quotes here, not '%s': a name computed by the "
                      "script cannot be checked before Gmsh reads it",
                      file_cmd, w);
      for (size_t k = 0; k < sizeof refused / sizeof refused[0]; k++)
        if (strcmp(w, refused[k].word) == 0)
          return refuse(sc, file, line, w,
                        "%s %s: flexmb does not run a script that says it (remove it, or mesh "
                        "the file with the gmsh program, gmsh FILE.geo -2 -o FILE.msh, and name "
                        "the mesh with msh:)",
                        w, refused[k].does);
      if (strstr(w, "Executable"))
        return refuse(sc, file, line, w,
                      "%s names a program to run: flexmb does not run a script that sets it", w);
      if (!strcmp(w, "Include") || !strcmp(w, "Merge") || !strcmp(w, "MergeWithBoundingBox") ||
          !strcmp(w, "ShapeFromFile")) {
        file_cmd = !strcmp(w, "Include")         ? "Include"
                   : !strcmp(w, "Merge")         ? "Merge"
                   : !strcmp(w, "ShapeFromFile") ? "ShapeFromFile"
                                                 : "MergeWithBoundingBox";
        if (!peek(t, n, i))
          return refuse(sc, file, line, file_cmd, "%s without a file name", file_cmd);
      }
      if (!strcmp(w, "Printf"))
        printf_at = line;
    } else {
      if (c == '(')
        depth_paren++;
      else if (c == ')')
        depth_paren -= depth_paren > 0;
      else if (c == ';')
        printf_at = 0, depth_paren = 0;
      else if (c == '>' && printf_at && depth_paren == 0)
        return refuse(sc, file, line, "Printf",
                      "Printf ... > FILE writes a file: flexmb does not run a script that says it");
      else if (file_cmd && c != ' ' && c != '\t' && c != '\r' && c != '(')
        return refuse(sc, file, line, file_cmd,
                      "%s takes a file name in quotes here: a name computed by the script "
                      "cannot be checked before Gmsh reads it",
                      file_cmd);
      i++;
    }
  }
  return FMB_OK;
}

static fmb_status scan_file(scan *sc, const char *path, int depth) {
  if (++sc->n_files > SCAN_FILES)
    return refuse(sc, path, 0, "Include", "the script reads more than %d files", SCAN_FILES);
  char *text = NULL;
  size_t len = 0;
  char what[PATH_MAX + 32];
  snprintf(what, sizeof what, "the script '%s'", path);
  fmb_status st = fmbi_input_read(path, FMB_INPUT_MAX_MESH, what, &text, &len, sc->err);
  if (!st)
    st = scan_text(sc, path, text, len, depth);
  free(text);
  return st;
}

/* The name ends with one of the extensions (case-insensitive) */
static int ends_with(const char *name, const char *a, const char *b) {
  size_t n = strlen(name), la = strlen(a), lb = b ? strlen(b) : 0;
  return (n > la && !strcasecmp(name + n - la, a)) ||
         (b && n > lb && !strcasecmp(name + n - lb, b));
}

/* A msh: or step: source: its name and its first bytes say what it is */
static fmb_status check_data_source(const fe_structure *s, const char *kind, fmb_error *err) {
  int msh = s->mesh_kind == 1;
  if (!(msh ? ends_with(s->mesh_file, ".msh", NULL) : ends_with(s->mesh_file, ".step", ".stp")))
    return fmb_errorf(err, FMB_ERR_INPUT, s->file, s->mesh_line, kind,
                      "'%s' is not named %s: Gmsh chooses how to read a file by its name, and "
                      "another name may be read as a script",
                      s->mesh_file, msh ? "FILE.msh" : "FILE.step or FILE.stp");
  FILE *fp = fmb_input_fopen(s->mesh_file, FMB_INPUT_MAX_MESH, NULL, err);
  if (!fp)
    return fmbi_input_locate(err, s->file, s->mesh_line, kind);
  char head[64] = "";
  size_t got = fread(head, 1, sizeof head - 1, fp);
  fclose(fp);
  head[got] = '\0';
  const char *p = head;
  while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
    p++;
  const char *sig = msh ? "$MeshFormat" : "ISO-10303-21";
  if (strncmp(p, sig, strlen(sig)) != 0 && !(msh && strncmp(p, "$NOD", 4) == 0))
    return fmb_errorf(err, FMB_ERR_INPUT, s->file, s->mesh_line, kind,
                      "'%s' does not begin with %s: it is not a %s file", s->mesh_file, sig,
                      msh ? "Gmsh mesh" : "STEP");
  return FMB_OK;
}

fmb_status fe_gmsh_check_source(const fe_structure *s, fmb_error *err) {
  static const char *const kinds[] = {"geo", "msh", "step"};
  const char *kind = kinds[s->mesh_kind];
  char what[1100];
  snprintf(what, sizeof what, "the mesh source '%s'", s->mesh_file);
  if (fmbi_input_check(s->mesh_file, FMB_INPUT_MAX_MESH, what, err))
    return fmbi_input_locate(err, s->file, s->mesh_line, kind);
  if (s->mesh_kind != 0)
    return check_data_source(s, kind, err);
  scan sc = {.s = s, .err = err};
  char dir[PATH_MAX];
  dir_of(s->mesh_file, dir, sizeof dir);
  if (!realpath(dir, sc.root))
    return fmbi_errorf_errno(err, errno, s->file, kind, "cannot resolve the folder of '%s'",
                             s->mesh_file);
  return scan_file(&sc, s->mesh_file, 0);
}
