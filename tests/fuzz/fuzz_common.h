/*
 * Shared by the libFuzzer harnesses of the file readers (tests/fuzz/fuzz_*.c, run by
 * tools/fuzz.sh) and by the test of the inputs they found (test_fuzz_regressions.c).
 *
 * The readers take paths, and a scenario names its model relative to itself; so each process
 * works in its own tree under $TMPDIR (/dev/shm in tools/fuzz.sh):
 *   flexmb-fuzz-XXXXXX/models/            copies of the shipped model files (models/)
 *   flexmb-fuzz-XXXXXX/models/wings/      the trimmed wings of tests/fuzz/models/wings (the
 *                                         shipped names and mode counts, a 2 x 6 mesh)
 *   flexmb-fuzz-XXXXXX/models/scenarios/  where a fuzzed scenario goes, so that `model:
 *                                         ../pre_impact_rigid.yaml` resolves as shipped, and
 *                                         `../../models/...` as from tests/data; with the
 *                                         tables of tests/data (tau.csv) and the shipped
 *                                         scenarios (models/scenarios, which studies name)
 *   flexmb-fuzz-XXXXXX/models/studies/    where a fuzzed study goes (`scenario:
 *                                         ../scenarios/...` resolves as shipped)
 * created at the first call and removed at exit.
 */
#ifndef FLEXMB_FUZZ_COMMON_H
#define FLEXMB_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "flexmb/flexmb.h"

/* Where each harness writes its input, relative to the models directory. */
#define FUZZ_MODEL "fuzz_model.yaml"
#define FUZZ_SCENARIO "scenarios/fuzz_scenario.yaml"
#define FUZZ_CAPTURE "scenarios/fuzz_capture.yaml"
#define FUZZ_MODAL "fuzz.fmbmodal.yaml"
#define FUZZ_TRACE "fuzz_trace.csv"
#define FUZZ_TABLE "scenarios/fuzz_table.csv"
#define FUZZ_URDF "fuzz.urdf"
#define FUZZ_STRUCTURE "fuzz_structure.yaml"
#define FUZZ_STUDY "studies/fuzz_study.yaml"
/* The URDF harness's fixed model file (FUZZ_URDF_MODEL), which mounts FUZZ_URDF on B0. */
#define FUZZ_URDF_MODEL "fuzz_urdf_model.yaml"
extern const char fuzz_urdf_model[];
/* The table harness's fixed scenario (FUZZ_TABLE_SCENARIO), whose inputs read FUZZ_TABLE. */
#define FUZZ_TABLE_SCENARIO "scenarios/fuzz_table.yaml"
extern const char fuzz_table_scenario[];

/* The work tree's models directory (created on the first call; exits on failure). */
const char *fuzz_models_dir(void);

/* Write the bytes to <models dir>/rel (replacing it) and put its path in path (FMB_PATH_MAX
 * bytes). Exits on failure. */
void fuzz_write(const char *rel, const uint8_t *data, size_t size, char *path);

/* A reader failed on the input (size bytes) written to path: abort, so that libFuzzer keeps
 * the input, unless err is a clean failure: a status other than FMB_OK with a message, a file
 * named for an input error, and a line that exists (0 .. lines + 1) when the file is path. */
void fuzz_check_failure(const char *reader, const fmb_error *err, const char *path,
                        const uint8_t *data, size_t size);

#endif
