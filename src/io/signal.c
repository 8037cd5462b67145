/* Input signals: constants, sinusoids, sums and tabulated time series. All memory is
 * allocated at construction; evaluation never allocates. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"

typedef enum { SIG_CONST, SIG_SINE, SIG_SUM, SIG_TABLE, SIG_SPINUP } sig_kind;

struct fmb_signal {
  sig_kind kind;
  double value;                           /* const */
  double amplitude, omega, phase, offset; /* sine */
  int n;                                  /* sum: terms; table: samples */
  fmb_signal **terms;                     /* sum */
  double *t, *v;                          /* table */
  double rate, ramp;                      /* spin-up: Omega_s, T */
  int derivative;                         /* spin-up: 0 angle, 1 rate, 2 acceleration */
};

static fmb_signal *sig_new(sig_kind kind) {
  fmb_signal *s = calloc(1, sizeof *s);
  if (s)
    s->kind = kind;
  return s;
}

fmb_signal *fmb_signal_const(double value) {
  fmb_signal *s = sig_new(SIG_CONST);
  if (s)
    s->value = value;
  return s;
}

fmb_signal *fmb_signal_sine(double amplitude, double omega, double phase, double offset) {
  fmb_signal *s = sig_new(SIG_SINE);
  if (!s)
    return NULL;
  s->amplitude = amplitude;
  s->omega = omega;
  s->phase = phase;
  s->offset = offset;
  return s;
}

fmb_signal *fmb_signal_sum(fmb_signal **terms, int n_terms) {
  fmb_signal *s = n_terms >= 0 ? sig_new(SIG_SUM) : NULL;
  if (s && n_terms > 0) {
    s->terms = malloc((size_t)n_terms * sizeof *s->terms);
    if (!s->terms) {
      free(s);
      s = NULL;
    }
  }
  if (!s) { /* ownership was transferred: release the terms on failure too */
    for (int i = 0; i < n_terms; i++)
      fmb_signal_free(terms[i]);
    return NULL;
  }
  s->n = n_terms;
  for (int i = 0; i < n_terms; i++)
    s->terms[i] = terms[i];
  return s;
}

fmb_signal *fmb_signal_table(const double *t, const double *v, int n) {
  return fmb_signal_table_err(t, v, n, NULL);
}

fmb_signal *fmb_signal_table_err(const double *t, const double *v, int n, fmb_error *err) {
  if (n < 1 || !t || !v) {
    fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "fmb_signal_table",
               "a table needs n >= 1 rows and both columns, got n = %d%s%s", n, t ? "" : ", t NULL",
               v ? "" : ", v NULL");
    return NULL;
  }
  for (int i = 0; i < n; i++)
    if (!isfinite(t[i]) || !isfinite(v[i]) || (i > 0 && !(t[i] > t[i - 1]))) {
      fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "fmb_signal_table",
                 !isfinite(t[i]) || !isfinite(v[i])
                     ? "row %d: a non-finite value (t = %g, v = %g)"
                     : "row %d: t = %g is not after the previous row's (t must increase strictly)",
                 i, t[i], v[i]);
      return NULL;
    }
  fmb_signal *s = sig_new(SIG_TABLE);
  if (s) {
    s->t = malloc((size_t)n * sizeof *s->t);
    s->v = malloc((size_t)n * sizeof *s->v);
  }
  if (!s || !s->t || !s->v) {
    fmb_signal_free(s);
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "fmb_signal_table", "out of memory for %d rows", n);
    return NULL;
  }
  memcpy(s->t, t, (size_t)n * sizeof *t);
  memcpy(s->v, v, (size_t)n * sizeof *v);
  s->n = n;
  return s;
}

fmb_signal *fmb_signal_spinup(double rate, double ramp_time, int derivative) {
  if (!isfinite(rate) || !(ramp_time > 0) || !isfinite(ramp_time) || derivative < 0 ||
      derivative > 2)
    return NULL;
  fmb_signal *s = sig_new(SIG_SPINUP);
  if (s)
    s->rate = rate, s->ramp = ramp_time, s->derivative = derivative;
  return s;
}

/* The spin-up of Kane, Ryan and Banerjee (J. Guidance 10(2), 1987, eq. 76): for t <= T
 *   Omega(t) = (Omega_s / T) [t - (T / 2 pi) sin(2 pi t / T)],
 * Omega_s after; its integral, the angle, (Omega_s / T) [t^2 / 2 + (T / 2 pi)^2 (cos(2 pi t /
 * T) - 1)] (Omega_s T / 2 at T, then + Omega_s (t - T)), and its derivative (Omega_s / T)
 * (1 - cos(2 pi t / T)) (0 after T). Before t = 0 all three are 0. */
static double spinup_eval(const fmb_signal *s, double t) {
  const double two_pi = 6.283185307179586;
  double W = s->rate, T = s->ramp, c = T / two_pi;
  if (t <= 0.0)
    return 0.0;
  if (t >= T)
    return s->derivative == 0 ? 0.5 * W * T + W * (t - T) : s->derivative == 1 ? W : 0.0;
  double x = two_pi * t / T;
  if (s->derivative == 0)
    return W / T * (0.5 * t * t + c * c * (cos(x) - 1.0));
  if (s->derivative == 1)
    return W / T * (t - c * sin(x));
  return W / T * (1.0 - cos(x));
}

/* Linear interpolation in a strictly increasing table, constant outside it. */
static double table_eval(const fmb_signal *s, double t) {
  if (t <= s->t[0])
    return s->v[0];
  if (t >= s->t[s->n - 1])
    return s->v[s->n - 1];
  int lo = 0, hi = s->n - 1; /* invariant: t[lo] < t < t[hi] */
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (s->t[mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  double u = (t - s->t[lo]) / (s->t[hi] - s->t[lo]);
  return s->v[lo] + u * (s->v[hi] - s->v[lo]);
}

double fmb_signal_eval(const fmb_signal *s, double t) {
  if (!s)
    return 0.0;
  switch (s->kind) {
  case SIG_CONST:
    return s->value;
  case SIG_SINE:
    return s->offset + s->amplitude * sin(s->omega * t + s->phase);
  case SIG_SUM: {
    double sum = 0.0;
    for (int i = 0; i < s->n; i++)
      sum += fmb_signal_eval(s->terms[i], t);
    return sum;
  }
  case SIG_TABLE:
    return table_eval(s, t);
  case SIG_SPINUP:
    return spinup_eval(s, t);
  }
  return 0.0;
}

void fmb_signal_free(fmb_signal *s) {
  if (!s)
    return;
  for (int i = 0; i < s->n && s->terms; i++)
    fmb_signal_free(s->terms[i]);
  free(s->terms);
  free(s->t);
  free(s->v);
  free(s);
}
