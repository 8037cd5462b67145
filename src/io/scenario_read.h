/*
 * Internal: the parts of a scenario file that the capture scenarios (capture_run.c) share
 * with the scenarios (scenario_file.c, which defines them): the model: field and the keys of
 * initial:.
 */
#ifndef FLEXMB_SCENARIO_READ_H
#define FLEXMB_SCENARIO_READ_H

#include <stddef.h>

#include "io/yaml_read.h"

/* The required "model:" field of root, a path relative to the scenario's directory, joined
 * into path (pathsz bytes) and checked to open; *line gets the field's line. */
fmb_status fmb_scenario_model_path(const fmb_yaml *y, struct fy_node *root, char *path,
                                   size_t pathsz, int *line);

/* A key of "initial:": a coordinate of m or 'd' + a coordinate (its rate), either with the
 * suffix "_deg" for a value in degrees. name gets the key without the suffix (namesz at least
 * the key's size), *rate and *deg what the key says. Returns the coordinate's index, -1 if the
 * key names no coordinate or rate. */
int fmb_scenario_initial_coord(const fmb_model *m, const char *key, char *name, size_t namesz,
                               int *rate, int *deg);

#endif /* FLEXMB_SCENARIO_READ_H */
