/* CSV text helpers (internal). */
#ifndef FLEXMB_IO_CSV_H
#define FLEXMB_IO_CSV_H

#include <stdio.h>

#include "flexmb/flexmb.h"

/* The header row: the n names separated by commas, then a newline. */
void fmbi_csv_write_header(FILE *fp, const char (*names)[FMB_NAME_MAX], int n);

/* Trim a CSV field in place (white space, surrounding double quotes); returns its start. */
char *fmbi_csv_trim(char *s);

/* The whole file into *text (malloc'd, NUL-terminated, *len bytes), for a reader that splits
 * it into C strings: FMB_ERR_INPUT naming the file when it cannot be read, is larger than
 * max_bytes, or holds a NUL byte (then with its line and byte offset: such a reader would stop
 * there and drop the rest of the line or of the file without a word). */
fmb_status fmbi_csv_read_text(const char *path, size_t max_bytes, char **text, size_t *len,
                              fmb_error *err);

#endif
