/* CSV text helpers (internal). */
#ifndef FLEXMB_IO_CSV_H
#define FLEXMB_IO_CSV_H

#include <stdio.h>

#include "flexmb/flexmb.h"

/* The header row: the n names separated by commas, then a newline. */
void fmb_csv_write_header(FILE *fp, const char (*names)[FMB_NAME_MAX], int n);

/* Trim a CSV field in place (white space, surrounding double quotes); returns its start. */
char *fmb_csv_trim(char *s);

#endif
