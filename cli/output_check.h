/* The CLI's check of an output path before a command writes it (flexmb/fileio.h). */
#ifndef FLEXMB_CLI_OUTPUT_CHECK_H
#define FLEXMB_CLI_OUTPUT_CHECK_H

#include "flexmb/files.h"
#include "flexmb/fileio.h"

/* Add to l the files path reads: sc's inputs when sc is the scenario loaded from path, else
 * the model file's (its URDFs and modal files); path itself as what. 0, or -1 when out of
 * memory. */
int fmb_cli_inputs_of(const char *path, const char *what, const fmb_scenario *sc, fmb_file_list *l);

/* 0 when out (given by option) may be written: a regular file or nothing, none of inputs nor
 * of outputs (either may be NULL); else the message (located, on stderr) and the exit code. */
int fmb_cli_check_output(const char *out, const char *option, const fmb_file_list *inputs,
                         const fmb_file_list *outputs);

/* 0 when the n outputs (paths[k] given by options[k], NULL skipped) are n files, else the
 * message and the exit code. */
int fmb_cli_check_distinct(const char *const *paths, const char *const *options, int n);

#endif
