/* point_out.c: how `point` and `curve` print a solved point: a CSV row, a
 * JSON object, a curve's text row, the text block of one condition; and the
 * JSON opening and the model's texts they share (ys__point_out.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "yawsweep/angle.h"
#include "yawsweep/flags.h"
#include "yawsweep/status.h"
#include "yawsweep/turbine.h"
#include "ys__point_out.h"

/* The status column: the code's name from the one vocabulary
 * (YS_STATUS_MAP), as in the NetCDF table's flag_meanings. */
static const char *status_word(int status)
{
  const char *name = ys_status_name(status);
  return name != NULL ? name : "failed";
}

/* Writes a JSON string literal (control characters and quotes escaped). */
/* The length of the well-formed UTF-8 sequence at s (RFC 3629: no
 * overlong forms, no surrogates, at most U+10FFFF), 0 if there is none. */
static size_t utf8_len(const unsigned char *s)
{
  const unsigned char c = s[0];
  size_t n;
  unsigned lo = 0x80, hi = 0xbf;
  if (c >= 0xc2 && c <= 0xdf)
    n = 2;
  else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    lo = c == 0xe0 ? 0xa0 : 0x80;
    hi = c == 0xed ? 0x9f : 0xbf;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    lo = c == 0xf0 ? 0x90 : 0x80;
    hi = c == 0xf4 ? 0x8f : 0xbf;
  } else
    return 0;
  if (s[1] < lo || s[1] > hi)
    return 0;
  for (size_t i = 2; i < n; i++)
    if (s[i] < 0x80 || s[i] > 0xbf)
      return 0;
  return n;
}

void ys__pt_json_str(FILE *f, const char *s)
{
  fputc('"', f);
  const unsigned char *p = (const unsigned char *)s;
  while (*p) {
    const unsigned char c = *p;
    if (c == '"' || c == '\\') {
      fprintf(f, "\\%c", c);
    } else if (c < 0x20 || c == 0x7f) {
      fprintf(f, "\\u%04x", c);
    } else if (c >= 0x80) {
      /* a path or name in another encoding: its bytes that are not UTF-8
       * as '?', so that the output stays JSON */
      const size_t n = utf8_len(p);
      if (n == 0) {
        fputc('?', f);
      } else {
        fwrite(p, 1, n, f);
        p += n;
        continue;
      }
    } else {
      fputc(c, f);
    }
    p++;
  }
  fputc('"', f);
}

/* JSON has no NaN: a failed point's ratios are null. */
void ys__pt_json_num(FILE *f, double v)
{
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs("null", f);
}

const char *const ys__pt_csv_header =
    "yaw_deg,power_ratio,rotor_speed_ratio,torque_ratio,thrust_ratio,status,"
    "omega0_rad_s,omega_rad_s,tsr0,tsr,power0_W,power_W,torque0_Nm,torque_Nm,thrust0_N,thrust_N,"
    "cp0,cp,ct0,ct,gain0,gain,n_eval,induction,rotor_speed_mode,flags,model,skew,momentum,"
    "wind_speed,region0,region,pitch0_deg,pitch_deg,power_el0_W,power_el_W,induction0,induction_a";

double ys__pt_region(const ys_state *s)
{
  return s->region > 0 ? (double)s->region / 10.0 : NAN;
}

/* Flags as "a|b" in CSV (the field separator is taken). */
static const char *flags_text(uint32_t flags, char *buf, size_t n, char sep)
{
  ys_flags_describe(flags, buf, n);
  for (char *c = buf; *c; c++)
    if (*c == ',')
      *c = sep;
  return buf;
}

void ys__pt_print_csv_row(double yaw_deg, double wind_speed, const ys_point *pt, const char *ind,
                          const char *spd, const char *model, const char *skew, const char *mom)
{
  const ys_state *a = &pt->aligned, *y = &pt->yawed;
  char fl[256];
  printf("%.17g,%.17g,%.17g,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
         "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%s,%s,%s,%s,%s,%s,%.17g,",
         yaw_deg, pt->power_ratio, pt->rotor_speed_ratio, pt->torque_ratio, pt->thrust_ratio,
         status_word(pt->info.status), a->omega, y->omega, a->tsr, y->tsr, a->power, y->power,
         a->torque, y->torque, a->thrust, y->thrust, a->cp, y->cp, a->ct, y->ct, a->gain, y->gain,
         pt->info.n_eval, ind, spd, flags_text(pt->flags, fl, sizeof(fl), '|'), model, skew, mom,
         wind_speed);
  printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", ys__pt_region(a), ys__pt_region(y),
         a->pitch * 180.0 / M_PI, y->pitch * 180.0 / M_PI, a->power_el, y->power_el, a->induction,
         y->induction);
}

static void print_json_state(const char *name, const ys_state *s)
{
  printf("\"%s\": {\"omega_rad_s\": ", name);
  ys__pt_json_num(stdout, s->omega);
  printf(", \"tsr\": ");
  ys__pt_json_num(stdout, s->tsr);
  printf(", \"power_W\": ");
  ys__pt_json_num(stdout, s->power);
  printf(", \"torque_Nm\": ");
  ys__pt_json_num(stdout, s->torque);
  printf(", \"thrust_N\": ");
  ys__pt_json_num(stdout, s->thrust);
  printf(", \"cp\": ");
  ys__pt_json_num(stdout, s->cp);
  printf(", \"ct\": ");
  ys__pt_json_num(stdout, s->ct);
  printf(", \"gain\": ");
  ys__pt_json_num(stdout, s->gain);
  printf(", \"region\": ");
  ys__pt_json_num(stdout, ys__pt_region(s));
  printf(", \"pitch_deg\": ");
  ys__pt_json_num(stdout, s->pitch * 180.0 / M_PI);
  printf(", \"power_el_W\": ");
  ys__pt_json_num(stdout, s->power_el);
  printf(", \"axial_induction\": ");
  ys__pt_json_num(stdout, s->induction);
  printf("}");
}

void ys__pt_print_json_point(double yaw_deg, double wind_speed, const ys_point *pt)
{
  printf("{\"yaw_deg\": %.17g, \"wind_speed\": %.17g, \"power_ratio\": ", yaw_deg, wind_speed);
  ys__pt_json_num(stdout, pt->power_ratio);
  printf(", \"rotor_speed_ratio\": ");
  ys__pt_json_num(stdout, pt->rotor_speed_ratio);
  printf(", \"torque_ratio\": ");
  ys__pt_json_num(stdout, pt->torque_ratio);
  printf(", \"thrust_ratio\": ");
  ys__pt_json_num(stdout, pt->thrust_ratio);
  printf(", \"status\": \"%s\", \"reason\": ", status_word(pt->info.status));
  ys__pt_json_str(stdout, pt->info.reason);
  printf(", \"n_eval\": %d, \"flags\": [", pt->info.n_eval);
  for (size_t i = 0, k = 0; i < ys_flag_count(); i++)
    if (pt->flags & ys_flag_bit(i))
      printf("%s\"%s\"", k++ ? ", " : "", ys_flag_name(i));
  printf("], ");
  print_json_state("aligned", &pt->aligned);
  printf(", ");
  print_json_state("yawed", &pt->yawed);
  printf("}");
}

void ys__pt_print_text_point(double yaw_deg, const ys_point *pt)
{
  const ys_state *a = &pt->aligned, *y = &pt->yawed;
  char fl[256];
  printf("yaw %+.4g deg: P_r %.6f  Omega_r %.6f  T_r %.6f  F_r %.6f  [%s]\n", yaw_deg,
         pt->power_ratio, pt->rotor_speed_ratio, pt->torque_ratio, pt->thrust_ratio,
         pt->info.reason[0] ? pt->info.reason : status_word(pt->info.status));
  if (pt->flags)
    printf("  flags: %s\n", ys_flags_describe(pt->flags, fl, sizeof(fl)));
  printf("  %-8s %12s %8s %12s %12s %12s %7s %7s %6s %9s\n", "state", "omega rad/s", "tsr",
         "power W", "torque N m", "thrust N", "C_p", "C_t", "region", "pitch deg");
  printf("  %-8s %12.6f %8.4f %12.6g %12.6g %12.6g %7.4f %7.4f %6.3g %9.4f\n", "aligned", a->omega,
         a->tsr, a->power, a->torque, a->thrust, a->cp, a->ct, ys__pt_region(a),
         a->pitch * 180.0 / M_PI);
  printf("  %-8s %12.6f %8.4f %12.6g %12.6g %12.6g %7.4f %7.4f %6.3g %9.4f\n", "yawed", y->omega,
         y->tsr, y->power, y->torque, y->thrust, y->cp, y->ct, ys__pt_region(y),
         y->pitch * 180.0 / M_PI);
}

/* The model's settings as text, for every output format. */
void ys__pt_describe_model(const ys_model *m, ys__pt_model_text *mt)
{
  ys_induction_describe(m, mt->ind, sizeof(mt->ind));
  ys_speed_describe(m, mt->spd, sizeof(mt->spd));
  ys_skew_describe(m, mt->skw, sizeof(mt->skw));
  ys_bem_describe(m, mt->bem, sizeof(mt->bem));
  mt->name = ys_model_name(m);
  mt->mom = ys_momentum_describe(m);
}

void ys__pt_print_json_head(const ys_turbine *t, const ys__pt_model_text *mt, const ys_model *m,
                            double wind_speed, double gain, double fitted_shear,
                            double rotor_veer_deg)
{
  printf("{\"turbine\": ");
  ys__pt_json_str(stdout, t->name);
  printf(", \"model\": ");
  ys__pt_json_str(stdout, mt->name);
  printf(", \"induction\": ");
  ys__pt_json_str(stdout, mt->ind);
  printf(", \"momentum\": ");
  ys__pt_json_str(stdout, mt->mom);
  printf(", \"skew\": ");
  ys__pt_json_str(stdout, mt->skw);
  printf(", \"bem\": ");
  ys__pt_json_str(stdout, mt->bem);
  printf(", \"rotor_speed\": ");
  ys__pt_json_str(stdout, mt->spd);
  printf(", \"controller\": ");
  ys__pt_json_str(stdout, ys_controller_describe(m));
  printf(", \"geometry\": ");
  ys__pt_json_str(stdout, ys_geometry_describe(m));
  printf(", \"tilt_deg\": %.17g, \"cone_deg\": %.17g", ys_angle_deg(t->tilt),
         ys_angle_deg(t->precone));
  printf(", \"wind_speed\": ");
  if (isnan(wind_speed))
    printf("null"); /* each point has its own */
  else
    printf("%.17g", wind_speed);
  printf(", \"gain\": %.17g, \"gain0\": %.17g", gain, t->k0);
  printf(", \"resolution\": {\"radial\": %zu, \"azimuth\": %zu}", m->n_radial, m->n_azimuth);
  printf(", \"profile\": {\"shear_fit\": ");
  ys__pt_json_num(stdout, fitted_shear);
  printf(", \"veer_deg\": ");
  ys__pt_json_num(stdout, rotor_veer_deg);
  printf("}, \"points\": [");
}

void ys__pt_print_curve_row(int winds, double wind_speed, double yaw_deg, const ys_point *pt)
{
  char fl[256];
  if (winds)
    printf("%8.3f ", wind_speed);
  printf("%8.3f %10.6f %10.6f %10.6f %10.6f %6.3g %9.4f  %s%s%s\n", yaw_deg, pt->power_ratio,
         pt->rotor_speed_ratio, pt->torque_ratio, pt->thrust_ratio, ys__pt_region(&pt->yawed),
         pt->yawed.pitch * 180.0 / M_PI, pt->info.status == YS_OK ? "ok" : pt->info.reason,
         pt->flags ? " " : "", pt->flags ? ys_flags_describe(pt->flags, fl, sizeof(fl)) : "");
}
