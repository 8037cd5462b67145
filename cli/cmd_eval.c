/* flexmb eval MODEL STATES.csv: generalized accelerations for given states. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flexmb/files.h"

typedef struct {
  const double *tau; /* [ny] */
  const double *wrench;
  int ny, n;
} eval_inputs_t;

static int const_inputs(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)state;
  eval_inputs_t *e = user;
  memcpy(tau, e->tau, sizeof(double) * (size_t)e->ny);
  memcpy(wrench, e->wrench, sizeof(double) * 6 * (size_t)e->n);
  return 0;
}

static int split(char *line, char **f, int max) {
  int n = 0;
  char *s = line;
  while (n < max) {
    f[n++] = s;
    char *c = strchr(s, ',');
    if (!c)
      break;
    *c = '\0';
    s = c + 1;
  }
  for (int i = 0; i < n; i++) {
    char *e = f[i] + strlen(f[i]);
    while (e > f[i] && (e[-1] == '\n' || e[-1] == '\r' || e[-1] == ' '))
      *--e = '\0';
    while (*f[i] == ' ')
      f[i]++;
  }
  return n;
}

int fmb_cli_eval(int argc, char **argv) {
  if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    printf("usage: flexmb eval MODEL.yaml STATES.csv\n\n"
           "STATES.csv has a header row naming columns: generalized coordinates (theta1, x1,\n"
           "a2_1, ...), rates with a leading d (dtheta1, ...), and optionally hinge torques\n"
           "tau_<coord> (N m) and t. Missing coordinates and rates are 0. For each row,\n"
           "prints a CSV row of the generalized accelerations dd<coord> (eq. 113), with\n"
           "full double precision.\n");
    return 0;
  }
  if (argc != 3) {
    fprintf(stderr, "usage: flexmb eval MODEL.yaml STATES.csv\n");
    return 2;
  }
  fmb_error err;
  fmb_model *m = fmb_model_load(argv[1], &err);
  if (!m)
    return fmb_cli_report(&err);
  FILE *fp = fopen(argv[2], "r");
  if (!fp) {
    fprintf(stderr, "flexmb: %s: cannot open the states file\n", argv[2]);
    fmb_model_free(m);
    return 4;
  }
  int ny = fmb_model_ny(m), n = fmb_model_nbody(m), ns = fmb_model_nstate(m);
  double *state = calloc((size_t)ns, sizeof(double)), *ds = calloc((size_t)ns, sizeof(double));
  double *tau = calloc((size_t)ny, sizeof(double)), *wr = calloc(6 * (size_t)n, sizeof(double));
  static char line[1 << 16], *f[1024];
  int map[1024]; /* column -> kind*100000 + index */
  int nc = 0, rc = 0, lineno = 1;
  fmb_data *d = fmb_data_create(m, NULL, &err);
  if (!state || !ds || !tau || !wr || !d) {
    rc = 5;
    goto out;
  }
  eval_inputs_t ei = {tau, wr, ny, n};
  fmb_data_set_input(d, const_inputs, &ei);
  if (!fgets(line, sizeof line, fp)) {
    fprintf(stderr, "flexmb: %s:1: empty states file\n", argv[2]);
    rc = 2;
    goto out;
  }
  nc = split(line, f, 1024);
  for (int c = 0; c < nc; c++) {
    int iy;
    if (!strcmp(f[c], "t"))
      map[c] = -1;
    else if ((iy = fmb_model_find_coord(m, f[c])) >= 0)
      map[c] = iy;
    else if (f[c][0] == 'd' && (iy = fmb_model_find_coord(m, f[c] + 1)) >= 0)
      map[c] = 100000 + iy;
    else if (!strncmp(f[c], "tau_", 4) && (iy = fmb_model_find_coord(m, f[c] + 4)) >= 0)
      map[c] = 200000 + iy;
    else {
      fprintf(stderr, "flexmb: %s:1: unknown column '%s'\n", argv[2], f[c]);
      rc = 2;
      goto out;
    }
  }
  for (int i = 0; i < ny; i++)
    printf(i ? ",dd%s" : "dd%s", fmb_model_coord_name(m, i));
  printf("\n");
  while (fgets(line, sizeof line, fp)) {
    lineno++;
    if (line[0] == '\n' || line[0] == '\0')
      continue;
    int k = split(line, f, 1024);
    if (k != nc) {
      fprintf(stderr, "flexmb: %s:%d: expected %d values, found %d\n", argv[2], lineno, nc, k);
      rc = 2;
      goto out;
    }
    memset(state, 0, sizeof(double) * (size_t)ns);
    memset(tau, 0, sizeof(double) * (size_t)ny);
    double t = 0;
    for (int c = 0; c < nc; c++) {
      char *end;
      double v = strtod(f[c], &end);
      if (end == f[c] || *end != '\0' || !isfinite(v)) {
        fprintf(stderr, "flexmb: %s:%d: column '%d': not a finite number: '%s'\n", argv[2], lineno,
                c + 1, f[c]);
        rc = 2;
        goto out;
      }
      if (map[c] == -1)
        t = v;
      else if (map[c] >= 200000)
        tau[map[c] - 200000] = v;
      else if (map[c] >= 100000)
        state[ny + map[c] - 100000] = v;
      else
        state[map[c]] = v;
    }
    if (fmb_forward(m, d, t, state, ds, &err) != FMB_OK) {
      rc = fmb_cli_report(&err);
      goto out;
    }
    for (int i = 0; i < ny; i++)
      printf(i ? ",%.17g" : "%.17g", ds[ny + i]);
    printf("\n");
  }
out:
  fclose(fp);
  free(state);
  free(ds);
  free(tau);
  free(wr);
  fmb_data_free(d);
  fmb_model_free(m);
  return rc;
}
