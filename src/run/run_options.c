/* The computational path of a run: the scenario's options with the run options applied. */
#include "flexmb/run.h"
#include "run/run_options.h"

fmb_options fmbi_run_path(const fmb_options *scenario, const fmb_run_options *ro) {
  fmb_options o = *scenario;
  if (ro && ro->solver_set) {
    o.solver = ro->solver;
    if (!ro->assembly_set && o.assembly == FMB_ASSEMBLY_ARTICULATED)
      o.assembly = FMB_ASSEMBLY_COMPOSITE;
  }
  if (ro && ro->assembly_set)
    o.assembly = ro->assembly;
  return o;
}
