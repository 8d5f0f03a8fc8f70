/* tablebus_asm.c: the assembler of received tables (ys__tablebus.h), with
 * no DDS in it: every header and chunk sample checked on its own, the
 * chunks placed straight into a ys_table or a lookup table, the chain and
 * the content hash checked before a table is handed on as an event. */
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/flags.h"
#include "ys__axis.h"
#include "ys__participant.h"
#include "ys__tablebus_layout.h"

/* ---- the assembler ----------------------------------------------------------- */

enum { A_OPEN = 0, A_DONE = 1 };

/* Errors reported per table before the rest are only counted. */
#define MAX_ERRORS_PER_TABLE 8
/* Events waiting at most; more errors than that are dropped (and counted). */
#define MAX_EVENTS 4096

typedef struct atab {
  char job[128];
  uint64_t hash; /* the key */
  int state;     /* A_OPEN, A_DONE (handed on; later samples are ignored) */
  /* shape: from the header or from the first chunk */
  int have_shape;
  uint64_t points, pairs;
  uint32_t chunk_records, n_chunks;
  /* header */
  int have_header;
  ys_table meta; /* axes and metadata; with WANT_TABLE also the cells */
  ys_summary summary;
  int have_summary;
  uint64_t prefix, values_hash;
  /* chunks */
  uint8_t *got;
  uint64_t *h_in, *h_out;
  uint32_t n_got;
  ys_lut *lut; /* WANT_LUT */
  int chain_reported;
  unsigned n_errors;
} atab;

struct ys__asm {
  int want;
  char job[128];
  int any_job;
  atab *tabs[YS__ASM_MAX_TABLES];
  size_t n_tabs;
  ys__rx_event *ev;
  size_t ev_head, ev_n, ev_cap;
  uint64_t ev_dropped;
};

int ys__asm_create(int want, const char *job, ys__asm **out)
{
  if (out == NULL || (want & (YS__RX_WANT_TABLE | YS__RX_WANT_LUT)) == 0)
    return YS_ERR_INVAL;
  ys__asm *a = calloc(1, sizeof(*a));
  if (a == NULL)
    return YS_ERR_NOMEM;
  a->want = want;
  a->any_job = job == NULL;
  if (job != NULL)
    ys__strlcpy(a->job, job, sizeof(a->job));
  *out = a;
  return YS_OK;
}

/* Frees what a table holds (its data, not its identity). */
static void atab_clear(atab *e)
{
  ys_table_free(&e->meta);
  if (e->have_summary)
    ys_summary_free(&e->summary);
  e->have_summary = 0;
  free(e->got);
  free(e->h_in);
  free(e->h_out);
  e->got = NULL;
  e->h_in = e->h_out = NULL;
  ys_lut_destroy(e->lut);
  e->lut = NULL;
  e->have_shape = e->have_header = 0;
  e->n_got = 0;
  e->chain_reported = 0;
}

void ys__rx_event_release(ys__rx_event *ev)
{
  if (ev == NULL)
    return;
  if (ev->table != NULL) {
    ys_table_free(ev->table);
    free(ev->table);
  }
  if (ev->summary != NULL) {
    ys_summary_free(ev->summary);
    free(ev->summary);
  }
  ys_lut_destroy(ev->lut);
  ev->table = NULL;
  ev->summary = NULL;
  ev->lut = NULL;
}

void ys__asm_destroy(ys__asm *a)
{
  if (a == NULL)
    return;
  for (size_t i = 0; i < a->n_tabs; i++) {
    atab_clear(a->tabs[i]);
    free(a->tabs[i]);
  }
  for (size_t i = 0; i < a->ev_n; i++)
    ys__rx_event_release(&a->ev[(a->ev_head + i) % a->ev_cap]);
  free(a->ev);
  free(a);
}

/* A new event at the end of the queue, NULL when it is full (errors only
 * are ever dropped: the caller says which events must get through). */
static ys__rx_event *push(ys__asm *a, ys__rx_kind kind, const char *job, uint64_t hash)
{
  if (a->ev_n == a->ev_cap) {
    if (a->ev_cap >= MAX_EVENTS && kind == YS__RX_ERROR) {
      a->ev_dropped++;
      return NULL;
    }
    size_t cap = a->ev_cap ? 2 * a->ev_cap : 16;
    ys__rx_event *nev = malloc(cap * sizeof(*nev));
    if (nev == NULL)
      return NULL;
    for (size_t i = 0; i < a->ev_n; i++)
      nev[i] = a->ev[(a->ev_head + i) % a->ev_cap];
    free(a->ev);
    a->ev = nev;
    a->ev_cap = cap;
    a->ev_head = 0;
  }
  ys__rx_event *ev = &a->ev[(a->ev_head + a->ev_n++) % a->ev_cap];
  memset(ev, 0, sizeof(*ev));
  ev->kind = kind;
  ys__strlcpy(ev->job_id, job, sizeof(ev->job_id));
  ev->content_hash = hash;
  return ev;
}

int ys__asm_next(ys__asm *a, ys__rx_event *ev)
{
  if (a->ev_n == 0)
    return 0;
  *ev = a->ev[a->ev_head];
  a->ev_head = (a->ev_head + 1) % a->ev_cap;
  a->ev_n--;
  return 1;
}

static void report(ys__asm *a, atab *e, const char *job, uint64_t hash, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* An error about table (job, hash): "table JOB (content HASH): ...". */
static void report(ys__asm *a, atab *e, const char *job, uint64_t hash, const char *fmt, ...)
{
  if (e != NULL && e->n_errors++ >= MAX_ERRORS_PER_TABLE)
    return;
  ys__rx_event *ev = push(a, YS__RX_ERROR, job, hash);
  if (ev == NULL)
    return;
  char safe[128];
  int k =
      snprintf(ev->msg, sizeof(ev->msg),
               "table %s (content %016" PRIx64 "): ", ys__sanitize(job, safe, sizeof(safe)), hash);
  va_list ap;
  va_start(ap, fmt);
  if (k > 0 && (size_t)k < sizeof(ev->msg))
    vsnprintf(ev->msg + k, sizeof(ev->msg) - (size_t)k, fmt, ap);
  va_end(ap);
  if (e != NULL && e->n_errors == MAX_ERRORS_PER_TABLE)
    snprintf(ev->msg + strlen(ev->msg), sizeof(ev->msg) - strlen(ev->msg),
             " (further errors of this table are not reported)");
}

static atab *find(ys__asm *a, const char *job, uint64_t hash)
{
  for (size_t i = 0; i < a->n_tabs; i++)
    if (a->tabs[i]->hash == hash && strcmp(a->tabs[i]->job, job) == 0)
      return a->tabs[i];
  return NULL;
}

static atab *add(ys__asm *a, const char *job, uint64_t hash)
{
  if (a->n_tabs == YS__ASM_MAX_TABLES) {
    /* Make room by forgetting the oldest table already handed on. */
    size_t k = 0;
    while (k < a->n_tabs && a->tabs[k]->state != A_DONE)
      k++;
    if (k == a->n_tabs) {
      report(a, NULL, job, hash, "more than %d tables in progress: ignored", YS__ASM_MAX_TABLES);
      return NULL;
    }
    atab_clear(a->tabs[k]);
    free(a->tabs[k]);
    memmove(&a->tabs[k], &a->tabs[k + 1], (a->n_tabs - k - 1) * sizeof(a->tabs[0]));
    a->n_tabs--;
  }
  atab *e = calloc(1, sizeof(*e));
  if (e == NULL)
    return NULL;
  ys__strlcpy(e->job, job, sizeof(e->job));
  e->hash = hash;
  a->tabs[a->n_tabs++] = e;
  return e;
}

static int wanted(const ys__asm *a, const char *job)
{
  return job[0] != '\0' && (a->any_job || strcmp(a->job, job) == 0);
}

/* A shape every sample of one table must agree on; msg gets why not. */
static int shape_ok(uint64_t points, uint64_t pairs, uint32_t chunk_records, uint32_t n_chunks,
                    char *msg, size_t n)
{
  if (points == 0 || points > YS_JOB_MAX_POINTS)
    snprintf(msg, n, "points: %" PRIu64 " is outside [1, %d]", points, YS_JOB_MAX_POINTS);
  else if (pairs == 0 || pairs > points || points % pairs != 0)
    snprintf(msg, n, "pairs: %" PRIu64 " does not divide the %" PRIu64 " points", pairs, points);
  else if (chunk_records == 0 || chunk_records > YS__CHUNK_RECORDS_MAX)
    snprintf(msg, n, "chunk_records: %u is outside [1, %u]", (unsigned)chunk_records,
             (unsigned)YS__CHUNK_RECORDS_MAX);
  else if (n_chunks != ys__tb_chunks_for(points, pairs, chunk_records))
    snprintf(msg, n,
             "n_chunks: %u, but %" PRIu64 " points and %" PRIu64 " pairs in chunks of %u "
             "records make %" PRIu64,
             (unsigned)n_chunks, points, pairs, (unsigned)chunk_records,
             ys__tb_chunks_for(points, pairs, chunk_records));
  else
    return 1;
  return 0;
}

static int same_shape(const atab *e, uint64_t points, uint64_t pairs, uint32_t chunk_records,
                      uint32_t n_chunks, char *msg, size_t n)
{
  if (e->points != points)
    snprintf(msg, n, "points: %" PRIu64 ", the table has %" PRIu64, points, e->points);
  else if (e->pairs != pairs)
    snprintf(msg, n, "pairs: %" PRIu64 ", the table has %" PRIu64, pairs, e->pairs);
  else if (e->chunk_records != chunk_records)
    snprintf(msg, n, "chunk_records: %u, the table has %u", (unsigned)chunk_records,
             (unsigned)e->chunk_records);
  else if (e->n_chunks != n_chunks)
    snprintf(msg, n, "n_chunks: %u, the table has %u", (unsigned)n_chunks, (unsigned)e->n_chunks);
  else
    return 1;
  return 0;
}

/* Gives table e its shape and the arrays chunks are placed into. */
static int set_shape(ys__asm *a, atab *e, uint64_t points, uint64_t pairs, uint32_t chunk_records,
                     uint32_t n_chunks)
{
  e->points = points;
  e->pairs = pairs;
  e->chunk_records = chunk_records;
  e->n_chunks = n_chunks;
  e->got = calloc(n_chunks, 1);
  e->h_in = calloc(n_chunks, sizeof(uint64_t));
  e->h_out = calloc(n_chunks, sizeof(uint64_t));
  if (e->got == NULL || e->h_in == NULL || e->h_out == NULL)
    return YS_ERR_NOMEM;
  if (a->want & YS__RX_WANT_TABLE) {
    /* calloc: the pages come as the chunks fill them. */
    ys_table *t = &e->meta;
    t->cells = calloc(points, sizeof(ys_cell));
    t->filled = calloc(points, 1);
    t->ref = calloc(pairs, sizeof(ys_cell));
    if (!t->cells || !t->filled || !t->ref)
      return YS_ERR_NOMEM;
  }
  if ((a->want & YS__RX_WANT_LUT) && ys_lut_build_create(points, &e->lut) != YS_OK)
    return YS_ERR_NOMEM;
  e->have_shape = 1;
  return YS_OK;
}

static int check_axis(const char *name, const dds_sequence_double *s, char *msg, size_t n)
{
  char why[160];
  if (ys__axis_check(name, s->_length, s->_buffer, why, sizeof(why)) == YS_OK)
    return 1;
  snprintf(msg, n, "%s: %s", name, why);
  return 0;
}

static int copy_axis(double **dst, const dds_sequence_double *s)
{
  *dst = malloc(s->_length * sizeof(double));
  if (*dst == NULL)
    return 0;
  memcpy(*dst, s->_buffer, s->_length * sizeof(double));
  return 1;
}

static void finish(ys__asm *a, atab *e);

/* Every chunk and the header: checks the chain and hands the table on. */
static void try_complete(ys__asm *a, atab *e)
{
  if (e->state != A_OPEN || !e->have_header || !e->have_shape || e->n_got < e->n_chunks)
    return;
  for (uint32_t k = 0; k < e->n_chunks; k++) {
    const uint64_t want = k == 0 ? e->prefix : e->h_out[k - 1];
    if (e->h_in[k] != want) {
      if (!e->chain_reported)
        report(a, e, e->job, e->hash,
               "chunk %u: hash_in %016" PRIx64 " does not continue %s (%016" PRIx64
               "): a chunk of another table; waiting for the right one",
               (unsigned)k, e->h_in[k], k == 0 ? "the header's axes" : "the chunk before", want);
      e->chain_reported = 1;
      return;
    }
  }
  if (e->h_out[e->n_chunks - 1] != e->values_hash) {
    if (!e->chain_reported)
      report(a, e, e->job, e->hash,
             "values_hash: the last chunk ends at %016" PRIx64 ", the header says %016" PRIx64,
             e->h_out[e->n_chunks - 1], e->values_hash);
    e->chain_reported = 1;
    return;
  }
  finish(a, e);
}

/* Hands a checked table on as a READY event and keeps only its identity. */
static void finish(ys__asm *a, atab *e)
{
  ys__rx_event *ev = push(a, YS__RX_READY, e->job, e->hash);
  if (ev == NULL)
    return; /* out of memory: stays open, tried again with the next sample */
  ev->job_hash = e->meta.job_hash;
  ev->points = e->points;
  ev->n_chunks = e->n_chunks;
  ys__strlcpy(ev->created, e->meta.created, sizeof(ev->created));
  ys__strlcpy(ev->software_version, e->meta.software_version, sizeof(ev->software_version));
  ys_diag d;
  ys_diag_clear(&d);
  if (e->lut != NULL) {
    int rc = ys_lut_build_finish(e->lut, &e->meta, &d);
    if (rc == YS_OK && e->have_summary)
      rc = ys_lut_set_summary(e->lut, &e->summary, &d);
    if (rc != YS_OK) {
      /* The header's axes were checked: only memory can fail here. */
      a->ev_n--;
      char msg[1400];
      report(a, e, e->job, e->hash, "building the lookup table: %s",
             ys_diag_format(&d, msg, sizeof(msg)));
      return;
    }
    ev->lut = e->lut;
    e->lut = NULL;
  }
  if (a->want & YS__RX_WANT_TABLE) {
    ev->table = malloc(sizeof(*ev->table));
    if (e->have_summary)
      ev->summary = malloc(sizeof(*ev->summary));
    if (ev->table == NULL || (e->have_summary && ev->summary == NULL)) {
      free(ev->table);
      free(ev->summary);
      ev->table = NULL;
      ev->summary = NULL;
      ys_lut_destroy(ev->lut);
      ev->lut = NULL;
      a->ev_n--;
      return;
    }
    *ev->table = e->meta;
    memset(&e->meta, 0, sizeof(e->meta));
    if (e->have_summary) {
      *ev->summary = e->summary;
      memset(&e->summary, 0, sizeof(e->summary));
      e->have_summary = 0;
    }
  }
  atab_clear(e);
  e->state = A_DONE;
}

/* A header event for table h (new, or seen again and alive). */
static void push_header(ys__asm *a, const yawsweep_Table *h)
{
  ys__rx_event *ev = push(a, YS__RX_HEADER, h->job_id, h->content_hash);
  if (ev != NULL) {
    ev->job_hash = h->job_hash;
    ev->points = h->points;
    ev->n_chunks = h->n_chunks;
    ys__strlcpy(ev->created, h->created, sizeof(ev->created));
    ys__strlcpy(ev->software_version, h->software_version, sizeof(ev->software_version));
  }
}

/* A header instance that is no longer alive: withdrawn, or its server
 * gone; an open table of it can never complete. */
static void header_gone(ys__asm *a, atab *e, const yawsweep_Table *h, int instance_state)
{
  if (instance_state == DDS_ALIVE_INSTANCE_STATE)
    return;
  const int disposed = instance_state == DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE;
  push(a, disposed ? YS__RX_WITHDRAWN : YS__RX_GONE, h->job_id, h->content_hash);
  if (e != NULL && e->state == A_OPEN && e->have_header) {
    /* Nobody will send the rest: let it go. */
    report(a, e, e->job, e->hash, "%s with %u of %u chunks received: the table is dropped",
           disposed ? "withdrawn" : "its server went away", (unsigned)e->n_got,
           (unsigned)e->n_chunks);
    atab_clear(e);
  }
}

/* Every check of a header on its own: the axes, the counts, the shape, the
 * summaries and the content hash. On success *have_sum says whether sum
 * holds the summaries (the caller's to keep or free), n the axis lengths.
 * @retval 1 valid, 0 refused (reported) */
/* The header's axes in YS_AXIS_MAP's order, and their names. */
#define AXIS_SEQ(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)  &h->name,
#define AXIS_NAME(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm) #name,
static const char *const AXIS_NAMES[YS_N_AXES] = {YS_AXIS_MAP(AXIS_NAME)};

static int header_ok(ys__asm *a, atab *e, const yawsweep_Table *h, size_t n[YS_N_AXES],
                     ys_summary *sum, int *have_sum)
{
  char msg[512];
  const dds_sequence_double *const axs[YS_N_AXES] = {YS_AXIS_MAP(AXIS_SEQ)};
  *have_sum = 0;
  for (int k = 0; k < YS_N_AXES; k++)
    if (!check_axis(AXIS_NAMES[k], axs[k], msg, sizeof(msg))) {
      report(a, e, h->job_id, h->content_hash, "header: %s", msg);
      return 0;
    }
  uint64_t pts = 1, pairs = 1;
  for (int k = 0; k < YS_N_AXES; k++) {
    n[k] = axs[k]->_length;
    pts = pts <= UINT64_MAX / n[k] ? pts * n[k] : UINT64_MAX;
    if (k < YS_AXIS_ID_yaw)
      pairs *= n[k]; /* each axis at most YS_MAX_AXIS_LEN: no overflow */
  }
  if (pts != h->points) {
    report(a, e, h->job_id, h->content_hash, "header: points: %" PRIu64 ", the axes make %" PRIu64,
           h->points, pts);
    return 0;
  }
  if (pairs != h->pairs) {
    report(a, e, h->job_id, h->content_hash,
           "header: pairs: %" PRIu64 ", the shear, veer and wind speed axes make %" PRIu64,
           h->pairs, pairs);
    return 0;
  }
  if (!shape_ok(h->points, h->pairs, h->chunk_records, h->n_chunks, msg, sizeof(msg))) {
    report(a, e, h->job_id, h->content_hash, "header: %s", msg);
    return 0;
  }
  /* The turbine's name and source files: text a person reads (and a CSV's
   * '#' lines hold), so checked as such. */
  for (const char *p = h->turbine_name; *p; p++)
    if ((unsigned char)*p < 0x20 || *p == 0x7f) {
      report(a, e, h->job_id, h->content_hash,
             "header: turbine_name: holds a control character at byte %zu",
             (size_t)(p - h->turbine_name));
      return 0;
    }
  for (uint32_t i = 0; i < h->turbine_sources._length; i++) {
    ys_source src;
    ys_diag sd;
    ys_diag_clear(&sd);
    ys__strlcpy(src.path, h->turbine_sources._buffer[i].path, sizeof(src.path));
    ys__strlcpy(src.sha256, h->turbine_sources._buffer[i].sha256, sizeof(src.sha256));
    if (ys_source_check(&src, i, "", "turbine_sources", &sd) != YS_OK) {
      report(a, e, h->job_id, h->content_hash, "header: %s: %s", sd.field, sd.msg);
      return 0;
    }
  }
  uint32_t may_lack = 0;
  for (size_t k = 0; k < YS__CELL_N_FIELDS; k++)
    if (ys__cell_optional(&ys__cell_fields[k]))
      may_lack |= ys__cell_bit(&ys__cell_fields[k]);
  if (h->absent & ~may_lack) {
    report(a, e, h->job_id, h->content_hash,
           "header: absent: %#x names values every table has (only %#x may be absent)",
           (unsigned)h->absent, (unsigned)may_lack);
    return 0;
  }
  if (h->summary.present) {
    size_t values = h->summary.yaw_abs._length + 5 * (size_t)h->pairs +
                    (size_t)h->pairs * h->summary.yaw_abs._length +
                    3 * (size_t)h->pairs * n[YS_AXIS_ID_yaw] + 4;
    if (values > YS__SUMMARY_MAX_VALUES) {
      report(a, e, h->job_id, h->content_hash, "header: summary: %zu values, more than %u", values,
             (unsigned)YS__SUMMARY_MAX_VALUES);
      return 0;
    }
    int rc = ys__tb_summary_take(h, sum, msg, sizeof(msg));
    if (rc != YS_OK) {
      report(a, e, h->job_id, h->content_hash, "header: %s",
             rc == YS_ERR_NOMEM ? "out of memory" : msg);
      return 0;
    }
    *have_sum = 1;
  }
  const uint64_t want_hash = *have_sum ? ys__tb_hash_summary(h->values_hash, sum) : h->values_hash;
  if (want_hash != h->content_hash) {
    report(a, e, h->job_id, h->content_hash,
           "header: content_hash: its values_hash %016" PRIx64 "%s give%s %016" PRIx64
           ", not the key",
           h->values_hash, *have_sum ? " and summaries" : "", *have_sum ? "" : "s", want_hash);
    if (*have_sum)
      ys_summary_free(sum);
    *have_sum = 0;
    return 0;
  }
  return 1;
}

/* The table's description from its header (the shape is set). */
static int header_take(atab *e, const yawsweep_Table *h, const size_t n[YS_N_AXES])
{
  ys_table *t = &e->meta;
  int ok = 1;
#define TAKE_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  t->n_##name = n[YS_AXIS_ID_##name];                                                              \
  ok = ok && copy_axis(&t->name, &h->name);
  YS_AXIS_MAP(TAKE_AXIS)
#undef TAKE_AXIS
  if (!ok)
    return 0;
  t->gain_relative = h->gain_relative ? 1 : 0;
  ys__strlcpy(t->job_name, h->job_id, sizeof(t->job_name));
  ys__strlcpy(t->turbine_name, h->turbine_name, sizeof(t->turbine_name));
  t->turbine_hash = h->turbine_hash;
  t->job_hash = h->job_hash;
  ys__strlcpy(t->model_name, h->model, sizeof(t->model_name));
  ys__strlcpy(t->induction, h->induction, sizeof(t->induction));
  ys__strlcpy(t->skew, h->skew, sizeof(t->skew));
  ys__strlcpy(t->momentum, h->momentum, sizeof(t->momentum));
  ys__strlcpy(t->controller, h->controller, sizeof(t->controller));
  ys__strlcpy(t->geometry, h->geometry, sizeof(t->geometry));
  ys__strlcpy(t->bem, h->bem, sizeof(t->bem));
  ys__strlcpy(t->rotor_speed, h->rotor_speed, sizeof(t->rotor_speed));
  t->n_radial = h->n_radial;
  t->n_azimuth = h->n_azimuth;
  t->k0 = h->k0;
  t->pitch = h->pitch;
  t->xtol_rel = h->xtol_rel;
  t->maxeval = h->maxeval;
  t->absent = h->absent;
  ys__strlcpy(t->created, h->created, sizeof(t->created));
  ys__strlcpy(t->software_version, h->software_version, sizeof(t->software_version));
  t->rotor_diameter = h->rotor_diameter;
  t->hub_height = h->hub_height;
  t->rated_power = h->rated_power;
  t->gearbox_ratio = h->gearbox_ratio;
  t->tilt = h->tilt;
  t->cone = h->cone;
  free(t->sources);
  t->sources = NULL;
  t->n_sources = 0;
  /* header_ok() checked them: only memory can fail here. */
  if (ys__sources_from_sample(&h->turbine_sources, &t->sources, &t->n_sources, h->job_id,
                              "turbine_sources", NULL) != YS_OK)
    return 0;
  const dds_sequence_double *const axs[YS_N_AXES] = {YS_AXIS_MAP(AXIS_SEQ)};
  const double *ax[YS_N_AXES];
  for (int k = 0; k < YS_N_AXES; k++)
    ax[k] = axs[k]->_buffer;
  e->prefix = ys__tb_prefix_hash(h->job_hash, n, ax, h->gain_relative);
  e->values_hash = h->values_hash;
  return 1;
}

void ys__asm_header(ys__asm *a, const yawsweep_Table *h, int valid, int instance_state)
{
  if (!wanted(a, h->job_id))
    return;
  atab *e = find(a, h->job_id, h->content_hash);
  if (!valid) {
    header_gone(a, e, h, instance_state);
    return;
  }
  if (e != NULL && (e->have_header || e->state == A_DONE)) {
    /* The same table again (another server of the same file, or a server
     * that came back): nothing new, but it is alive. */
    push_header(a, h);
    return;
  }
  size_t n[YS_N_AXES];
  ys_summary sum;
  int have_sum;
  if (!header_ok(a, e, h, n, &sum, &have_sum))
    return;
  char msg[512];
  if (e == NULL && (e = add(a, h->job_id, h->content_hash)) == NULL)
    goto drop_sum;
  if (e->have_shape &&
      !same_shape(e, h->points, h->pairs, h->chunk_records, h->n_chunks, msg, sizeof(msg))) {
    /* Chunks came first with another shape: the header decides. */
    report(a, e, h->job_id, h->content_hash,
           "chunks received before the header disagree with it (%s): dropped", msg);
    atab_clear(e);
  }
  if (!e->have_shape &&
      set_shape(a, e, h->points, h->pairs, h->chunk_records, h->n_chunks) != YS_OK) {
    report(a, e, h->job_id, h->content_hash, "out of memory for %" PRIu64 " points", h->points);
    atab_clear(e);
    goto drop_sum;
  }
  if (!header_take(e, h, n)) {
    report(a, e, h->job_id, h->content_hash, "out of memory");
    atab_clear(e);
    goto drop_sum;
  }
  if (have_sum) {
    e->summary = sum;
    e->have_summary = 1;
  }
  e->have_header = 1;
  e->chain_reported = 0;
  push_header(a, h);
  try_complete(a, e);
  return;
drop_sum:
  if (have_sum)
    ys_summary_free(&sum);
}

void ys__asm_chunk(ys__asm *a, const yawsweep_TableChunk *c)
{
  if (!wanted(a, c->job_id))
    return;
  atab *e = find(a, c->job_id, c->content_hash);
  if (e != NULL && e->state == A_DONE)
    return; /* the same content again */
  char msg[512];
  const uint32_t k = c->index;
  if (!shape_ok(c->points, c->pairs, c->chunk_records, c->n_chunks, msg, sizeof(msg))) {
    report(a, e, c->job_id, c->content_hash, "chunk %u: %s", (unsigned)k, msg);
    return;
  }
  if (k >= c->n_chunks) {
    report(a, e, c->job_id, c->content_hash, "chunk %u: index: not below n_chunks %u", (unsigned)k,
           (unsigned)c->n_chunks);
    return;
  }
  if (e != NULL && e->have_shape &&
      !same_shape(e, c->points, c->pairs, c->chunk_records, c->n_chunks, msg, sizeof(msg))) {
    report(a, e, c->job_id, c->content_hash, "chunk %u: %s", (unsigned)k, msg);
    return;
  }
  uint64_t c0, nc, r0, nr;
  ys__tb_chunk_range(c->points, c->pairs, c->chunk_records, k, &c0, &nc, &r0, &nr);
  if (c->first_point != c0 || c->first_pair != r0) {
    report(a, e, c->job_id, c->content_hash,
           "chunk %u: %s: %" PRIu64 ", chunk %u starts at %" PRIu64, (unsigned)k,
           c->first_point != c0 ? "first_point" : "first_pair",
           c->first_point != c0 ? c->first_point : c->first_pair, (unsigned)k,
           c->first_point != c0 ? c0 : r0);
    return;
  }
  const struct {
    const char *name;
    uint32_t len;
    uint64_t want;
  } lens[] = {
#define SEQ_LEN(name, kind, ref, csv, check, units, ln, aln) {#name, c->name._length, nc},
      YS_CELL_MAP(SEQ_LEN)
#undef SEQ_LEN
#define REF_LEN(name, kind, ref, csv, check, units, ln, aln)                                       \
  YS__CELL_IF_##ref({"ref_" #name, c->ref_##name._length, nr}, )
          YS_CELL_MAP(REF_LEN)
#undef REF_LEN
  };
  for (size_t v = 0; v < sizeof(lens) / sizeof(lens[0]); v++)
    if (lens[v].len != lens[v].want) {
      report(a, e, c->job_id, c->content_hash, "chunk %u: %s: %u values, chunk %u holds %" PRIu64,
             (unsigned)k, lens[v].name, (unsigned)lens[v].len, (unsigned)k, lens[v].want);
      return;
    }
  for (uint64_t i = 0; i < nc; i++)
    if (c->flags._buffer[i] & ~YS_FLAGS_KNOWN) {
      report(a, e, c->job_id, c->content_hash,
             "chunk %u: flags: point %" PRIu64 " holds unknown flag bits %#x", (unsigned)k,
             c0 + i + 1, (unsigned)(c->flags._buffer[i] & ~YS_FLAGS_KNOWN));
      return;
    }
  for (uint64_t r = 0; r < nr; r++)
    if (c->ref_flags._buffer[r] & ~YS_FLAGS_KNOWN) {
      report(a, e, c->job_id, c->content_hash,
             "chunk %u: ref_flags: pair %" PRIu64 " holds unknown flag bits %#x", (unsigned)k,
             r0 + r + 1, (unsigned)(c->ref_flags._buffer[r] & ~YS_FLAGS_KNOWN));
      return;
    }
  /* The chunk on its own, before it touches anything: a garbled one never
   * replaces a good one. */
  const uint64_t h = ys__tb_chunk_hash(c, nc, nr);
  if (h != c->hash_out) {
    report(a, e, c->job_id, c->content_hash,
           "chunk %u: hash_out: its values give %016" PRIx64 ", not %016" PRIx64 " (garbled)",
           (unsigned)k, h, c->hash_out);
    return;
  }
  if (e == NULL && (e = add(a, c->job_id, c->content_hash)) == NULL)
    return;
  if (!e->have_shape &&
      set_shape(a, e, c->points, c->pairs, c->chunk_records, c->n_chunks) != YS_OK) {
    report(a, e, c->job_id, c->content_hash, "out of memory for %" PRIu64 " points", c->points);
    atab_clear(e);
    return;
  }
  if (a->want & YS__RX_WANT_TABLE) {
    ys_table *t = &e->meta;
    for (uint64_t i = 0; i < nc; i++) {
      ys_cell *x = &t->cells[c0 + i];
#define UNPACK_CELL(name, kind, ref, csv, check, units, ln, aln) x->name = c->name._buffer[i];
      YS_CELL_MAP(UNPACK_CELL)
#undef UNPACK_CELL
      t->filled[c0 + i] = x->status != YS_CELL_NOT_COMPUTED;
    }
    for (uint64_t r = 0; r < nr; r++)
      ys__tb_chunk_ref(c, r, &t->ref[r0 + r]);
  }
  if (e->lut != NULL && nc > 0)
    ys_lut_build_cells(e->lut, c0, nc, c->power_ratio._buffer, c->rotor_speed_ratio._buffer,
                       c->torque_ratio._buffer, c->thrust_ratio._buffer, c->status._buffer,
                       c->flags._buffer);
  if (!e->got[k]) {
    e->got[k] = 1;
    e->n_got++;
  }
  if (e->h_in[k] != c->hash_in || e->h_out[k] != c->hash_out)
    e->chain_reported = 0; /* something changed: check the chain again */
  e->h_in[k] = c->hash_in;
  e->h_out[k] = c->hash_out;
  try_complete(a, e);
}

size_t ys__asm_pending(const ys__asm *a, char *buf, size_t n)
{
  size_t count = 0, used = 0;
  if (n > 0)
    buf[0] = '\0';
  for (size_t i = 0; i < a->n_tabs; i++) {
    const atab *e = a->tabs[i];
    if (e->state != A_OPEN || (!e->have_shape && !e->have_header))
      continue;
    count++;
    uint32_t first = 0;
    while (first < e->n_chunks && e->got[first])
      first++;
    char safe[128], line[512];
    int k;
    if (e->n_got < e->n_chunks)
      k = snprintf(line, sizeof(line),
                   "table %s (content %016" PRIx64 "): %s, %u of %u chunks, first missing %u\n",
                   ys__sanitize(e->job, safe, sizeof(safe)), e->hash,
                   e->have_header ? "header received" : "no header yet", (unsigned)e->n_got,
                   (unsigned)e->n_chunks, (unsigned)first);
    else
      k = snprintf(line, sizeof(line), "table %s (content %016" PRIx64 "): %s, all %u chunks%s\n",
                   ys__sanitize(e->job, safe, sizeof(safe)), e->hash,
                   e->have_header ? "header received" : "no header yet", (unsigned)e->n_chunks,
                   e->chain_reported ? ", but they do not chain (see above)" : "");
    if (k > 0 && used + (size_t)k < n) {
      memcpy(buf + used, line, (size_t)k + 1);
      used += (size_t)k;
    }
  }
  return count;
}
