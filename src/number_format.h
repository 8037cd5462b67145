/* Fast exact double-to-text for CSV output (internal; see number_format.c). */
#ifndef FLEXMB_NUMBER_FORMAT_H
#define FLEXMB_NUMBER_FORMAT_H

#include <stdio.h>

/* Writes x with 17 significant digits in the layout of %.17g (at most 25 chars + NUL) and
 * returns the length. The text reads back (strtod) to exactly x. */
int fmb_format_double(char *buf, double x);
/* One CSV field: a comma unless it is the first of its row, then the value. */
void fmb_csv_put(FILE *fp, int first, double v);

#endif
