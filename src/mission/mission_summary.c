/* The summary of a mission: the keys it adds to the run's summary JSON, and its report in
 * words. */
#include <math.h>
#include <stdio.h>

#include "mission/mission_internal.h"
#include "run/summary_json.h"

static const char *plan_name(const fmb_mission *ms) {
  return ms->plan == FMB_PLAN_CIRCLE ? "circle" : "joint";
}
static const char *profile_name(const fmb_mission *ms) {
  return ms->profile == FMB_PROFILE_QUINTIC ? "quintic" : "cubic";
}

void fmbi_mission_summary_json(FILE *fp, const fmb_mission *ms, const fmb_mission_summary *s) {
  double dpos[3], deul[3], peak[FMB_MISSION_MAX_TIPS];
  for (int i = 0; i < 3; i++) {
    dpos[i] = s->base_pos1[i] - s->base_pos0[i];
    deul[i] = s->base_euler1[i] - s->base_euler0[i];
  }
  for (int i = 0; i < s->n_tips; i++)
    peak[i] = fmax(s->tip_max_motion[i], s->tip_max_residual[i]);
  fmbi_json_str(fp, "plan", plan_name(ms));
  fmbi_json_str(fp, "profile", profile_name(ms));
  fmbi_json_str(fp, "control",
                ms->control == FMB_CONTROL_PRESCRIBED ? "prescribed" : "computed_torque");
  fmbi_json_str(fp, "base_mode", ms->base == FMB_BASE_FREE ? "free" : "attitude_hold");
  fmbi_json_num(fp, "t_move_s", s->t_lock);
  fmbi_json_named(fp, "max_tip_deflection_m", s->n_tips, s->tip_column, s->tip_max_motion);
  fmbi_json_named(fp, "residual_tip_deflection_m", s->n_tips, s->tip_column, s->tip_max_residual);
  fmbi_json_named(fp, "peak_tip_deflection_m", s->n_tips, s->tip_column, peak);
  fmbi_json_vec(fp, "base_position_start_m", s->base_pos0, 3);
  fmbi_json_vec(fp, "base_position_end_m", s->base_pos1, 3);
  fmbi_json_vec(fp, "base_position_change_m", dpos, 3);
  fmbi_json_vec(fp, "base_euler_start_rad", s->base_euler0, 3);
  fmbi_json_vec(fp, "base_euler_end_rad", s->base_euler1, 3);
  fmbi_json_vec(fp, "base_euler_change_rad", deul, 3);
  fmbi_json_num(fp, "base_max_position_excursion_m", s->base_pos_excursion);
  fmbi_json_num(fp, "base_max_rotation_excursion_rad", s->base_rot_excursion);
  fmbi_json_named(fp, "peak_joint_torque_Nm", s->n_joints, s->joint_name, s->peak_torque_motion);
  fmbi_json_named(fp, "peak_lock_torque_Nm", s->n_joints, s->joint_name, s->peak_torque_locked);
  fmbi_json_int(fp, "ik_samples", s->ik_samples);
  fmbi_json_num(fp, "ik_max_position_residual_m", s->ik_max_pos_residual);
  fmbi_json_num(fp, "ik_max_orientation_residual_rad", s->ik_max_rot_residual);
  fmbi_json_num(fp, "tracking_max_position_error_m", s->track_max_pos_error);
  fmbi_json_num(fp, "tracking_max_orientation_error_rad", s->track_max_rot_error);
}

void fmb_mission_print_summary(FILE *fp, const fmb_mission *ms, const fmb_mission_summary *s) {
  fprintf(fp, "mission: %s plan, %s profile, %s, moving 0-%g s, %s base, run to %g s\n",
          plan_name(ms), profile_name(ms),
          ms->control == FMB_CONTROL_PRESCRIBED ? "prescribed motion" : "computed torque",
          s->t_lock, ms->base == FMB_BASE_FREE ? "free-floating" : "attitude-held", s->run.t_end);
  fprintf(fp, "  tip deflection (mm):      during motion   after lock (residual)\n");
  for (int i = 0; i < s->n_tips; i++)
    fprintf(fp, "    %-10s %20.4f %20.4f\n", s->tip_column[i], 1e3 * s->tip_max_motion[i],
            1e3 * s->tip_max_residual[i]);
  fprintf(fp, "  base position change (m):  [%.6g, %.6g, %.6g]  (max excursion %.6g m)\n",
          s->base_pos1[0] - s->base_pos0[0], s->base_pos1[1] - s->base_pos0[1],
          s->base_pos1[2] - s->base_pos0[2], s->base_pos_excursion);
  fprintf(fp, "  base attitude change (deg): [%.6g, %.6g, %.6g]  (max rotation %.6g deg)\n",
          (s->base_euler1[0] - s->base_euler0[0]) * 180 / 3.14159265358979323846,
          (s->base_euler1[1] - s->base_euler0[1]) * 180 / 3.14159265358979323846,
          (s->base_euler1[2] - s->base_euler0[2]) * 180 / 3.14159265358979323846,
          s->base_rot_excursion * 180 / 3.14159265358979323846);
  fprintf(fp, "  peak joint torque (N m), moving / locked:\n   ");
  for (int j = 0; j < s->n_joints; j++)
    fprintf(fp, " %s %.4g/%.4g", s->joint_name[j], s->peak_torque_motion[j],
            s->peak_torque_locked[j]);
  fprintf(fp, "\n");
  if (s->ik_samples)
    fprintf(fp, "  IK: %d samples, max residual %.3g m, %.3g rad\n", s->ik_samples,
            s->ik_max_pos_residual, s->ik_max_rot_residual);
  fprintf(fp, "  task frame vs plan in O1: max %.3g m, %.3g rad\n", s->track_max_pos_error,
          s->track_max_rot_error);
  fprintf(fp, "  momentum drift %.2e, angular momentum drift %.2e (relative)\n",
          s->run.momentum_drift, s->run.angmom_drift);
}
