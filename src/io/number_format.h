/* Fast exact double-to-text for CSV output (internal; see number_format.c). */
#ifndef FLEXMB_NUMBER_FORMAT_H
#define FLEXMB_NUMBER_FORMAT_H

#include <stdio.h>

/* Writes x with 17 significant digits in the layout of %.17g (at most 25 chars + NUL) and
 * returns the length. The text reads back (strtod) to exactly x. */
int fmbi_format_double(char *buf, double x);
/* A CSV row built in memory and written in large pieces (one fwrite per row or per 4 KB),
 * not one call per field:  fmbi_csv_row r; fmbi_csv_row_begin(&r, fp);
 * fmbi_csv_row_put(&r, v) for each field; fmbi_csv_row_end(&r) writes the newline. */
typedef struct fmbi_csv_row {
  FILE *fp;
  size_t n;
  int fields;
  char buf[4096];
} fmbi_csv_row;
void fmbi_csv_row_begin(fmbi_csv_row *r, FILE *fp);
void fmbi_csv_row_put(fmbi_csv_row *r, double v);
void fmbi_csv_row_end(fmbi_csv_row *r);

#endif
