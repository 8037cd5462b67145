/* Gmsh under guard (src/fe/gmsh_script.c, src/fe/gmsh_sandbox.c): the scan of a .geo refuses
 * at the script's line what the child process would stop; the child process itself, with the
 * scan left out, survives a script's Exit (direct, through Include, inside If), runs no shell
 * command and writes no file, and a mesh too large for its memory cap is a located error; the
 * mesh it sends back equals the one made in this process, bit for bit. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "fe/gmsh_sandbox.h"
#include "fe/structure.h"
#include "testutil.h"

static const char *dir = "test_gmsh_sandbox.tmp";

static const char plate[] =
    "Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {1, 0.5, 0}; Point(4) = {0, 0.5, "
    "0};\n"
    "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
    "Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\n"
    "Physical Surface(\"plate\") = {1}; Physical Curve(\"root\") = {4};\n";

static void write_file(const char *name, const char *text) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "w");
  CHECK(fp != NULL);
  if (fp)
    fputs(text, fp), fclose(fp);
}

/* NAME.geo: the plate, then tail; NAME.yaml: its structure file (geo: on line 3) */
static void write_case(const char *name, const char *tail, const char *mesh_size) {
  char text[16384], file[128];
  snprintf(text, sizeof text, "%s%s", plate, tail);
  snprintf(file, sizeof file, "%s.geo", name);
  write_file(file, text);
  snprintf(text, sizeof text,
           "format: flexmb-structure\nversion: 1\ngeo: %s.geo\nmesh_size: %s\n"
           "materials:\n  al: {youngs: 7e10, poisson: 0.3, density: 2700}\n"
           "groups:\n  plate: {shell: {thickness: 0.002, material: al}}\n  root: {clamp: true}\n"
           "modes: 3\n",
           name, mesh_size);
  snprintf(file, sizeof file, "%s.yaml", name);
  write_file(file, text);
}

static int exists(const char *name) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return access(path, F_OK) == 0;
}

/* The scan's refusal of NAME (through fe_gmsh_load): at file:line, the message holding words */
static void refused(const char *name, const char *file, int line, const char *words) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
  fe_structure s;
  fmb_error err;
  memset(&err, 0, sizeof err);
  CHECK(fe_structure_read(path, &s, &err) == FMB_OK);
  fe_mesh m;
  CHECK(fe_gmsh_load(&s, &m, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.file, file) != NULL && err.line == line && strstr(err.msg, words) != NULL);
  if (!(strstr(err.file, file) && err.line == line && strstr(err.msg, words)))
    fprintf(stderr, "  %s: got %s:%d: %s\n", name, err.file, err.line, err.msg);
  fe_structure_free(&s);
}

/* NAME meshed in the child process alone (no scan): its status, err, and the mesh in m */
static fmb_status sandboxed(const char *name, fe_structure *s, fe_mesh *m, fmb_error *err) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
  memset(err, 0, sizeof *err);
  CHECK(fe_structure_read(path, s, err) == FMB_OK);
  fmb_status st = fe_gmsh_sandboxed(s, m, err);
  if (st)
    fprintf(stderr, "  %s: %s:%d: %s\n", name, err->file, err->line, err->msg);
  return st;
}

static void scan_refusals(void) {
  write_case("exit", "Exit;\n", "0.1");
  refused("exit", "exit.geo", 5, "Exit ends the process");
  write_file("inner.geo", "a = 1;\n/* Exit; in a comment is no command */\n  Exit ;\n");
  write_case("include", "// Include \"nothing.geo\";\nInclude \"inner.geo\";\n", "0.1");
  refused("include", "inner.geo", 3, "Exit ends the process");
  write_case("if", "If (1)\n  Exit;\nEndIf\n", "0.1");
  refused("if", "if.geo", 6, "Exit");
  write_case("system", "x = 1; SystemCall \"touch pwned\";\n", "0.1");
  refused("system", "system.geo", 5, "runs a shell command");
  write_case("outside", "Include \"../outside.geo\";\n", "0.1");
  write_file("../outside.geo", "a = 1;\n");
  refused("outside", "outside.geo", 5, "outside the script's folder");
  remove("outside.geo");
  write_case("computed", "Include StrCat(\"inner\", \".geo\");\n", "0.1");
  refused("computed", "computed.geo", 5, "takes a file name in quotes");
  write_case("printf", "Printf(\"%g\", 1 > 0);\nPrintf(\"x\") > \"out.txt\";\n", "0.1");
  refused("printf", "printf.geo", 6, "writes a file");
  write_case("onelab", "Solver.Executable0 = \"sh\";\n", "0.1");
  refused("onelab", "onelab.geo", 5, "names a program");
  /* a msh: source is a Gmsh mesh by its name and its first line: another name would be read
   * by Gmsh's script parser */
  write_file("script.txt", "SystemCall \"touch pwned\";\n");
  write_file("named.yaml", "format: flexmb-structure\nversion: 1\nmsh: script.txt\n"
                           "materials:\n  al: {youngs: 7e10, poisson: 0.3, density: 2700}\n"
                           "groups:\n  plate: {shell: {thickness: 0.002, material: al}}\n");
  refused("named", "named.yaml", 3, "is not named FILE.msh");
  write_file("script.msh", "SystemCall \"touch pwned\";\n");
  write_file("fake.yaml", "format: flexmb-structure\nversion: 1\nmsh: script.msh\n"
                          "materials:\n  al: {youngs: 7e10, poisson: 0.3, density: 2700}\n"
                          "groups:\n  plate: {shell: {thickness: 0.002, material: al}}\n");
  refused("fake", "fake.yaml", 3, "does not begin with $MeshFormat");
  CHECK(!exists("pwned"));
}

static void child_survives_exit(void) {
  static const char *const tails[] = {"Exit;\n", "Include \"inner.geo\";\n",
                                      "If (1) Exit; EndIf\n"};
  write_file("inner.geo", "Exit;\n");
  for (int k = 0; k < 3; k++) {
    char name[32];
    snprintf(name, sizeof name, "ends%d", k);
    write_case(name, tails[k], "0.1");
    fe_structure s;
    fe_mesh m;
    fmb_error err;
    CHECK(sandboxed(name, &s, &m, &err) == FMB_ERR_INPUT);
    CHECK(strstr(err.msg, "the Gmsh script ended Gmsh (Exit) before the mesh was made") != NULL);
    CHECK(err.line == 3 && strstr(err.file, "ends") != NULL && m.n_nodes == 0);
    fe_structure_free(&s);
  }
}

/* NAME: the plate, then the commands fmt asks (each %s the test folder's absolute path) */
static void write_commands(const char *name, const char *fmt) {
  char tail[8192], cwd[512], path[1024];
  CHECK(getcwd(cwd, sizeof cwd) != NULL);
  snprintf(path, sizeof path, "%s/%s", cwd, dir);
  snprintf(tail, sizeof tail, fmt, path, path);
  write_case(name, tail, "0.1");
}

static void child_runs_no_command(void) {
  fe_structure s;
  fe_mesh m;
  fmb_error err;
  /* a file written: Gmsh may not open it, and stops the script at its line */
  write_commands("writes", "Printf(\"written\") > \"%s/written.txt\";\nx = \"%s\";\n");
  CHECK(sandboxed("writes", &s, &m, &err) == FMB_ERR_INPUT && err.line == 3);
  CHECK(strstr(err.msg, "writes.geo', line 5: Unable to open file") != NULL);
  CHECK(!exists("written.txt"));
  fe_structure_free(&s);
  /* a folder made: not there (whatever Gmsh says of it) */
  write_commands("mkdir", "CreateDir \"%s/made\";\nx = \"%s\";\n");
  if (sandboxed("mkdir", &s, &m, &err) == FMB_OK)
    fe_mesh_free(&m);
  CHECK(!exists("made"));
  fe_structure_free(&s);
  /* a shell command: Gmsh finds no shell it may start and stops the script, at its line */
  write_commands("system", "SystemCall \"touch %s/pwned\";\nx = \"%s\";\n");
  CHECK(sandboxed("system", &s, &m, &err) == FMB_ERR_INPUT && err.line == 3);
  CHECK(strstr(err.msg, "system call") != NULL && !exists("pwned"));
  fe_structure_free(&s);
  write_commands("background", "NonBlockingSystemCall \"touch %s/pwned2\";\nx = \"%s\";\n");
  fmb_status st = sandboxed("background", &s, &m, &err);
  struct timespec ts = {0, 300000000}; /* a command started in the background had its time */
  nanosleep(&ts, NULL);
  CHECK(!exists("pwned2"));
  if (!st)
    fe_mesh_free(&m);
  fe_structure_free(&s);
}

/* The mesh through the pipe is the mesh made here, bit for bit */
static void same_mesh(void) {
  write_case("same", "Transfinite Curve{1, 3} = 9; Transfinite Curve{2, 4} = 5;\n", "0.05");
  fe_structure s;
  fe_mesh a, b;
  fmb_error err;
  CHECK(sandboxed("same", &s, &a, &err) == FMB_OK);
  CHECK(fe_gmsh_mesh_here(&s, &b, NULL, NULL, &err) == FMB_OK);
  CHECK(a.n_nodes == b.n_nodes && a.n_el == b.n_el && a.n_nodes > 0);
  if (a.n_nodes == b.n_nodes && a.n_el == b.n_el) {
    CHECK(!memcmp(a.x, b.x, sizeof(double) * 3 * (size_t)a.n_nodes));
    CHECK(!memcmp(a.el_type, b.el_type, sizeof(int) * (size_t)a.n_el));
    CHECK(!memcmp(a.el_nodes, b.el_nodes, sizeof(int) * 4 * (size_t)a.n_el));
    CHECK(!memcmp(a.el_group, b.el_group, sizeof(int) * (size_t)a.n_el));
    CHECK(!memcmp(a.gnode_ptr, b.gnode_ptr, sizeof(int) * (size_t)(s.n_groups + 1)));
    CHECK(!memcmp(a.gnode, b.gnode, sizeof(int) * (size_t)a.gnode_ptr[s.n_groups]));
  }
  fe_mesh_free(&a), fe_mesh_free(&b);
  fe_structure_free(&s);
}

/* A transfinite curve of 1e9 nodes, which the estimate from mesh_size cannot see: the child's
 * memory cap stops Gmsh, and the parent says so at the source's line */
static void memory_cap(void) {
  write_case("huge", "Transfinite Curve{1} = 1e9;\n", "0.1");
  fe_structure s;
  fe_mesh m;
  fmb_error err;
  CHECK(sandboxed("huge", &s, &m, &err) == FMB_ERR_INPUT && m.n_nodes == 0);
  CHECK(err.line == 3 && (strstr(err.msg, "memory cap") || strstr(err.msg, "could not mesh")));
  fe_structure_free(&s);
}

/* mesh_size far below the geometry's scale: refused from the estimate, at mesh_size's line */
static void estimate_refused(void) {
  write_case("tiny", "", "1e-9");
  fe_structure s;
  fe_mesh m;
  fmb_error err;
  CHECK(sandboxed("tiny", &s, &m, &err) == FMB_ERR_INPUT && err.line == 4);
  /* the estimate is the surface's 1.15 A / h^2 = 5.75e17 (A = 0.5 m^2), extrapolated from
   * the probes */
  const char *about = strstr(err.msg, "into about ");
  double n = about ? atof(about + 11) : 0;
  CHECK(n > 0.8 * 5.75e17 && n < 1.25 * 5.75e17 && strstr(err.msg, "more than the 4e6"));
  fe_structure_free(&s);
  /* a transfinite mesh does not depend on mesh_size: not refused */
  write_case("tiny_tf",
             "Transfinite Curve{1, 3} = 9; Transfinite Curve{2, 4} = 5; Transfinite Surface{1};\n",
             "1e-9");
  CHECK(sandboxed("tiny_tf", &s, &m, &err) == FMB_OK && m.n_nodes == 45);
  fe_mesh_free(&m);
  fe_structure_free(&s);
}

int main(void) {
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", dir, dir);
  CHECK(system(cmd) == 0);
  RUN_CASE(scan_refusals());
  RUN_CASE(child_survives_exit());
  RUN_CASE(child_runs_no_command());
  RUN_CASE(same_mesh());
  RUN_CASE(memory_cap());
  RUN_CASE(estimate_refused());
  TEST_MAIN_END();
}
