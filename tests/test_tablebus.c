/* test_tablebus.c: tables on the bus without DDS (idl/tablebus.c): a table
 * cut into a Table header and TableChunk samples and put back together, in
 * any order, into a ys_table and into a ys_lut, bit for bit and with its
 * summaries; the content hash does not depend on the cut; and every kind of
 * bad sample (garbled values, a chunk of another table, a missing chunk, an
 * index out of range, wrong lengths, unknown flags, a header whose hash or
 * shape is wrong, misshapen summaries) is refused with a message naming the
 * field, and never gives a table. The real processes are tested by
 * service.big_table and service.bad_tables. */
#include "ys_test.h"

#include "yawsweep/flags.h"
#include "yawsweep/job.h"
#include "ys__tablebus.h"

#define DEG (M_PI / 180.0)

/* A job shaped ns x nv x nw x ny x ng on the built-in turbine, from YAML. */
static void make_job(size_t ns, size_t nv, size_t nw, size_t ny, size_t ng, ys_job *job)
{
  char path[] = "/tmp/ys_test_tablebus_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fprintf(f, "name: chunky\nturbine: builtin\nmodel: {preset: paper}\ngrid:\n");
  fprintf(f, "  shear: \"-0.2:%g:0.1\"\n", -0.2 + 0.1 * (double)(ns - 1));
  fprintf(f, "  veer_deg: \"0:%g:5\"\n", 5.0 * (double)(nv - 1));
  fprintf(f, "  wind_speed: \"8:%g:1.5\"\n", 8.0 + 1.5 * (double)(nw - 1));
  fprintf(f, "  yaw_deg: \"-30:%g:2\"\n", -30.0 + 2.0 * (double)(ny - 1));
  fprintf(f, "  gain: \"0.9:%g:0.05\"\n", 0.9 + 0.05 * (double)(ng - 1));
  fclose(f);
  ys_diag d;
  ys_diag_clear(&d);
  const int rc = ys_job_load_yaml(path, job, &d);
  unlink(path);
  if (rc != YS_OK) {
    char buf[1400];
    fail_msg("job: %s", ys_diag_format(&d, buf, sizeof(buf)));
  }
  /* As if read from files: two sources, which travel with the job and
   * the table. */
  assert_int_equal(job->turbine.n_sources, 0);
  job->turbine.sources = calloc(2, sizeof(ys_source));
  assert_non_null(job->turbine.sources);
  job->turbine.n_sources = 2;
  snprintf(job->turbine.sources[0].path, YS_SOURCE_PATH_LEN, "decks/t.fst");
  snprintf(job->turbine.sources[1].path, YS_SOURCE_PATH_LEN, "decks/airfoils/a b.dat");
  for (int i = 0; i < 64; i++) {
    job->turbine.sources[0].sha256[i] = "0123456789abcdef"[i % 16];
    job->turbine.sources[1].sha256[i] = "fedcba9876543210"[i % 16];
  }
}

/* A table with made-up but plausible values, some failed and some flagged
 * cells, and failed references (no model: only the bits matter here). */
static void make_table(size_t ns, size_t nv, size_t nw, size_t ny, size_t ng, ys_table *t)
{
  ys_job job;
  make_job(ns, nv, nw, ny, ng, &job);
  assert_int_equal(ys_table_init(t, &job), YS_OK);
  ys_job_free(&job);
  const size_t n = ys_table_points(t);
  for (size_t i = 0; i < n; i++) {
    ys_cell *c = &t->cells[i];
    memset(c, 0, sizeof(*c));
    const double x = (double)i;
    c->power_ratio = 0.5 + 0.5 * cos(1e-3 * x);
    c->rotor_speed_ratio = 0.9 + 1e-4 * x;
    c->torque_ratio = 0.8 + 2e-5 * x;
    c->thrust_ratio = 0.7 + 3e-6 * x;
    c->omega = 1.0 + 1e-3 * x;
    c->power = 1e6 + x;
    c->torque = 2e5 + x;
    c->thrust = 3e5 + x;
    c->status = YS_OK;
    c->flags = i % 11 == 3 ? YS_FLAG_STALLED : 0;
    if (i % 17 == 5) {
      c->power_ratio = c->rotor_speed_ratio = c->torque_ratio = c->thrust_ratio = NAN;
      c->omega = c->power = c->torque = c->thrust = NAN;
      c->status = YS_ERR_NO_ROOT;
      c->flags = 0;
    }
    t->filled[i] = 1;
  }
  for (size_t p = 0; p < ns * nv * nw; p++) {
    ys_cell *r = &t->ref[p];
    r->omega = 1.0 + (double)p;
    r->power = 2e6 + (double)p;
    r->thrust = 4e5 + (double)p;
    r->torque = 3e5 + (double)p;
    r->status = p == 1 ? YS_ERR_NO_ROOT : YS_OK;
    r->flags = p == 2 ? YS_FLAG_ABOVE_RATED_SPEED : 0;
    ys__cell_as_reference(r);
  }
}

static void make_summary(const ys_table *t, size_t na, ys_summary *s)
{
  assert_int_equal(ys_summary_init(s, t->n_shear, t->n_veer, t->n_wind_speed, t->n_yaw, na), YS_OK);
  memcpy(s->shear, t->shear, t->n_shear * sizeof(double));
  memcpy(s->veer, t->veer, t->n_veer * sizeof(double));
  memcpy(s->wind_speed, t->wind_speed, t->n_wind_speed * sizeof(double));
  memcpy(s->yaw, t->yaw, t->n_yaw * sizeof(double));
  for (size_t a = 0; a < na; a++)
    s->yaw_abs[a] = (double)(a + 1) * 2.0 * DEG;
  const size_t n2 = ys_table_pairs(t), n3 = n2 * t->n_yaw;
  for (size_t p = 0; p < n2; p++) {
    s->pp_neg[p] = 2.0 + 0.01 * (double)p;
    s->pp_pos[p] = 3.0 - 0.01 * (double)p;
    s->pp_all[p] = 2.5;
    s->yaw_max[p] = -1.0 * DEG;
    s->power_ratio_max[p] = 1.001;
    for (size_t a = 0; a < na; a++)
      s->asymmetry[p * na + a] = -0.01 * (double)a;
  }
  for (size_t i = 0; i < n3; i++) {
    s->gain_opt[i] = 1.0 + 1e-3 * (double)i;
    s->power_gain_opt[i] = 1e-4 * (double)i;
    s->gain_opt_status[i] = i % 5 == 0 ? YS_SUMMARY_AT_BOUND : 0;
  }
  s->k0 = t->k0;
  s->gearbox_ratio = 97.0;
  s->gain_lo = 0.5;
  s->gain_hi = 1.5;
}

/* The samples of a table, in a test's hands. */
typedef struct wire {
  ys__table_plan plan;
  yawsweep_Table header;
  yawsweep_TableChunk *chunks;
  ys__chunk_buf *bufs;
} wire;

static void wire_make(const ys_table *t, const ys_summary *s, uint32_t records, wire *w)
{
  ys_diag d;
  ys_diag_clear(&d);
  assert_int_equal(ys__table_plan_make(t, s, records, &w->plan, &d), YS_OK);
  ys__table_header_fill(t, s, &w->plan, &w->header);
  w->chunks = calloc(w->plan.n_chunks, sizeof(*w->chunks));
  w->bufs = calloc(w->plan.n_chunks, sizeof(*w->bufs));
  assert_non_null(w->chunks);
  for (uint32_t k = 0; k < w->plan.n_chunks; k++) {
    assert_int_equal(ys__chunk_buf_init(&w->bufs[k], w->plan.chunk_records), YS_OK);
    ys__table_chunk_fill(t, &w->plan, k, &w->bufs[k], &w->chunks[k]);
  }
}

static void wire_free(wire *w)
{
  for (uint32_t k = 0; k < w->plan.n_chunks; k++)
    ys__chunk_buf_free(&w->bufs[k]);
  free(w->bufs);
  free(w->chunks);
  ys__table_plan_free(&w->plan);
}

/* What an assembler said, counted; the last READY kept. */
typedef struct heard {
  int ready, errors, headers, gone, withdrawn;
  char last_error[1400];
  ys__rx_event table;
} heard;

static void drain(ys__asm *a, heard *h)
{
  ys__rx_event ev;
  while (ys__asm_next(a, &ev)) {
    switch (ev.kind) {
    case YS__RX_READY:
      h->ready++;
      ys__rx_event_release(&h->table);
      h->table = ev;
      continue;
    case YS__RX_ERROR:
      h->errors++;
      snprintf(h->last_error, sizeof(h->last_error), "%s", ev.msg);
      break;
    case YS__RX_HEADER: h->headers++; break;
    case YS__RX_GONE: h->gone++; break;
    case YS__RX_WITHDRAWN: h->withdrawn++; break;
    }
    ys__rx_event_release(&ev);
  }
}

static void assert_same_table(const ys_table *a, const ys_table *b)
{
#define SAME_AXIS(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm)                      \
  assert_int_equal(a->n_##name, b->n_##name);                                                      \
  assert_memory_equal(a->name, b->name, a->n_##name * sizeof(double));
  YS_AXIS_MAP(SAME_AXIS)
#undef SAME_AXIS
  const size_t n = ys_table_points(a), np = ys_table_pairs(a);
  for (size_t i = 0; i < n; i++) {
    const ys_cell *x = &a->cells[i], *y = &b->cells[i];
    const double vx[8] = {x->power_ratio,  x->rotor_speed_ratio,
                          x->torque_ratio, x->thrust_ratio,
                          x->omega,        x->power,
                          x->torque,       x->thrust};
    const double vy[8] = {y->power_ratio,  y->rotor_speed_ratio,
                          y->torque_ratio, y->thrust_ratio,
                          y->omega,        y->power,
                          y->torque,       y->thrust};
    if (memcmp(vx, vy, sizeof(vx)) != 0 || x->status != y->status || x->flags != y->flags)
      fail_msg("cell %zu differs", i);
  }
  assert_memory_equal(a->ref, b->ref, np * sizeof(ys_cell));
  assert_string_equal(a->job_name, b->job_name);
  assert_true(a->job_hash == b->job_hash);
  assert_true(a->turbine_hash == b->turbine_hash);
  assert_true(a->k0 == b->k0);
  /* The turbine travels in the header. */
  const double ta[6] = {a->rotor_diameter, a->hub_height, a->rated_power,
                        a->gearbox_ratio,  a->tilt,       a->cone},
               tb[6] = {b->rotor_diameter, b->hub_height, b->rated_power,
                        b->gearbox_ratio,  b->tilt,       b->cone};
  assert_memory_equal(ta, tb, sizeof(ta));
  assert_true(isfinite(ta[0]) && ta[0] > 0.0);
  assert_int_equal(a->n_sources, b->n_sources);
  assert_true(a->n_sources == 2);
  assert_memory_equal(a->sources, b->sources, a->n_sources * sizeof(ys_source));
}

static void assert_same_summary(const ys_summary *a, const ys_summary *b)
{
  const size_t n2 = a->n_shear * a->n_veer * a->n_wind_speed, n3 = n2 * a->n_yaw,
               na = n2 * a->n_yaw_abs;
  assert_int_equal(a->n_wind_speed, b->n_wind_speed);
  assert_memory_equal(a->wind_speed, b->wind_speed, a->n_wind_speed * sizeof(double));
  assert_int_equal(a->n_yaw_abs, b->n_yaw_abs);
  assert_memory_equal(a->yaw_abs, b->yaw_abs, a->n_yaw_abs * sizeof(double));
  assert_memory_equal(a->pp_neg, b->pp_neg, n2 * sizeof(double));
  assert_memory_equal(a->power_ratio_max, b->power_ratio_max, n2 * sizeof(double));
  assert_memory_equal(a->asymmetry, b->asymmetry, na * sizeof(double));
  assert_memory_equal(a->gain_opt, b->gain_opt, n3 * sizeof(double));
  assert_memory_equal(a->gain_opt_status, b->gain_opt_status, n3 * sizeof(int32_t));
  assert_true(a->gearbox_ratio == b->gearbox_ratio && a->gain_hi == b->gain_hi);
}

/* A fixed permutation of 0..n-1 for n below 7919 (a prime): the chunks
 * arrive in any order. */
static uint32_t shuffled(uint32_t k, uint32_t n)
{
  return (uint32_t)(((uint64_t)k * 7919u + 13u) % n);
}

/* Header last, chunks shuffled, several chunk sizes: the table and its
 * summaries come back bit for bit, into a ys_table and into a ys_lut, and
 * the content hash is the same whatever the cut. */
static void roundtrip_any_order(void **state)
{
  (void)state;
  ys_table t;
  ys_summary s;
  make_table(3, 4, 2, 7, 3, &t); /* 504 points + 24 references */
  make_summary(&t, 3, &s);
  ys_lut *want = NULL;
  assert_int_equal(ys_lut_from_table(&t, &want, NULL), YS_OK);
  const uint64_t h_whole = ys__table_content_hash(&t, &s);
  assert_true(h_whole != ys__table_content_hash(&t, NULL)); /* the summaries count */
  static const uint32_t sizes[] = {1, 7, 100, 504, 527, 528, 65536};
  for (size_t z = 0; z < sizeof(sizes) / sizeof(sizes[0]); z++) {
    wire w;
    wire_make(&t, &s, sizes[z], &w);
    assert_true(w.plan.content_hash == h_whole);
    assert_int_equal(w.plan.n_chunks, (504 + 24 + sizes[z] - 1) / sizes[z]);
    ys__asm *a;
    assert_int_equal(ys__asm_create(YS__RX_WANT_TABLE | YS__RX_WANT_LUT, NULL, &a), YS_OK);
    heard h = {0};
    for (uint32_t k = 0; k < w.plan.n_chunks; k++) {
      ys__asm_chunk(a, &w.chunks[shuffled(k, w.plan.n_chunks)]);
      drain(a, &h);
    }
    char pending[2048];
    assert_int_equal(ys__asm_pending(a, pending, sizeof(pending)), 1);
    assert_non_null(strstr(pending, "no header yet, all "));
    assert_int_equal(h.ready, 0); /* no header yet */
    ys__asm_header(a, &w.header, 1, DDS_ALIVE_INSTANCE_STATE);
    drain(a, &h);
    if (h.errors)
      fail_msg("chunk size %u: %s", (unsigned)sizes[z], h.last_error);
    assert_int_equal(h.ready, 1);
    assert_non_null(h.table.table);
    assert_same_table(&t, h.table.table);
    assert_non_null(h.table.summary);
    assert_same_summary(&s, h.table.summary);
    assert_true(h.table.content_hash == h_whole);
    /* The lookup table built from the chunks answers as one built from the
     * table, with the summaries. */
    assert_non_null(h.table.lut);
    assert_non_null(ys_lut_get_summary(h.table.lut));
    const ys_lut_info *li = ys_lut_get_info(h.table.lut);
    assert_int_equal(li->n_sources, 2);
    assert_string_equal(li->sources[1].path, "decks/airfoils/a b.dat");
    assert_string_equal(li->sources[1].sha256, t.sources[1].sha256);
    for (int q = 0; q < 50; q++) {
      ys_lut_result r1, r2;
      const double x[5] = {-0.2 + 0.004 * q, 0.3 * DEG * q, (-30 + 1.1 * q) * DEG, 0.9 + 0.002 * q,
                           7.9 + 0.033 * q};
      const int a1 =
          ys_lut_eval(want, YS_LUT_LINEAR, YS_LUT_CLAMP, x[0], x[1], x[2], x[3], x[4], NULL, &r1);
      const int a2 = ys_lut_eval(h.table.lut, YS_LUT_LINEAR, YS_LUT_CLAMP, x[0], x[1], x[2], x[3],
                                 x[4], NULL, &r2);
      assert_int_equal(a1, a2);
      assert_memory_equal(&r1, &r2, sizeof(r1));
    }
    ys_summary_point sp;
    assert_int_equal(ys_lut_summary_at(h.table.lut, 0.0, 5 * DEG, 10 * DEG, 9.0, &sp), YS_OK);
    assert_true(isfinite(sp.gain_opt));
    /* The same samples again (a server that came back): nothing new, but
     * the header says the table is alive. */
    const int headers = h.headers;
    ys__asm_chunk(a, &w.chunks[0]);
    ys__asm_header(a, &w.header, 1, DDS_ALIVE_INSTANCE_STATE);
    drain(a, &h);
    assert_int_equal(h.ready, 1);
    assert_int_equal(h.errors, 0);
    assert_int_equal(h.headers, headers + 1);
    ys__rx_event_release(&h.table);
    ys__asm_destroy(a);
    wire_free(&w);
  }
  ys_lut_destroy(want);
  ys_summary_free(&s);
  ys_table_free(&t);
}

/* One bad sample, and what the assembler must say about it. Each spoils
 * the samples of a wire in place (its own buffers, never the table's). */
typedef struct bad_case {
  const char *name;
  void (*spoil)(wire *w);
  const char *message; /* a piece of the error */
} bad_case;

static void garble_value(wire *w)
{
  w->chunks[2].power_ratio._buffer[1] = 0.123;
}
static void garble_index(wire *w)
{
  w->chunks[1].index = w->plan.n_chunks + 3;
}
static void garble_length(wire *w)
{
  w->chunks[1].torque._length--;
}
static void garble_flags(wire *w)
{
  w->chunks[0].flags._buffer[0] |= 0x40000000u;
}
static void garble_first(wire *w)
{
  w->chunks[3].first_point += 1;
}
static void garble_shape(wire *w)
{
  w->chunks[2].n_chunks += 1;
}
static void garble_header_hash(wire *w)
{
  w->header.values_hash ^= 1;
}
static void garble_header_points(wire *w)
{
  w->header.points += 1;
}
static void garble_wind(wire *w)
{
  w->header.wind_speed._length = 0;
}
static void garble_summary(wire *w)
{
  w->header.summary.gain_opt._length--;
}
static double summary_copy[64];
static void garble_summary_value(wire *w)
{
  /* The header's summaries point into the summary itself: spoil a copy. */
  const uint32_t n = w->header.summary.gain_opt._length;
  assert_true(n <= 64);
  memcpy(summary_copy, w->header.summary.gain_opt._buffer, n * sizeof(double));
  summary_copy[4] = 7.0;
  w->header.summary.gain_opt._buffer = summary_copy;
}

static void garble_source_hash(wire *w)
{
  w->header.turbine_sources._buffer[1].sha256[7] = 'E';
}
static void garble_turbine_name(wire *w)
{
  w->header.turbine_name[2] = '\n';
}
static void garble_source_path(wire *w)
{
  w->header.turbine_sources._buffer[0].path[3] = '\n';
}

/* A chunk of another table in place of ours: valid on its own (its own
 * hash_in and hash_out), but it does not continue the chain. */
static ys_table other_table;
static wire other_wire;
static void foreign_chunk(wire *w)
{
  w->chunks[2] = other_wire.chunks[2];
  w->chunks[2].content_hash = w->header.content_hash;
}

static const bad_case BAD[] = {
    {"garbled value", garble_value, "chunk 2: hash_out: its values give"},
    {"index out of range", garble_index, "chunk 16: index: not below n_chunks 13"},
    {"wrong length", garble_length, "chunk 1: torque: 19 values, chunk 1 holds 20"},
    {"unknown flags", garble_flags, "chunk 0: flags: point 1 holds unknown flag bits"},
    {"wrong first point", garble_first, "chunk 3: first_point: 61, chunk 3 starts at 60"},
    {"wrong shape", garble_shape, "chunk 2: n_chunks: 14, but 252 points and 3 pairs"},
    {"header hash", garble_header_hash, "header: content_hash: its values_hash"},
    {"header points", garble_header_points, "header: points: 253, the axes make 252"},
    {"header wind speed", garble_wind, "header: wind_speed: axis 'wind_speed' has 0 values"},
    {"summary length", garble_summary, "header: summary.gain_opt: 20 values, the axes make 21"},
    {"summary value", garble_summary_value, "header: content_hash"},
    {"foreign chunk", foreign_chunk, "chunk 3: hash_in"},
    {"source hash", garble_source_hash,
     "header: turbine_sources[1].sha256: needs 64 lowercase hex digits"},
    {"turbine name", garble_turbine_name,
     "header: turbine_name: holds a control character at byte 2"},
    {"source path", garble_source_path,
     "header: turbine_sources[0].path: holds a control character at byte 3"},
};

/* Each bad sample alone among good ones: refused with a message naming the
 * field, no table while it stands; the good sample afterwards completes it. */
static void bad_samples_refused(void **state)
{
  (void)state;
  ys_table t;
  ys_summary s;
  make_table(1, 3, 1, 7, 12, &t); /* 252 points + 3 references in chunks of 20 */
  make_summary(&t, 2, &s);
  make_table(1, 3, 1, 7, 12, &other_table);
  other_table.cells[45].power = 7.0; /* chunk 2 of this one differs */
  wire_make(&other_table, NULL, 20, &other_wire);
  for (size_t b = 0; b < sizeof(BAD) / sizeof(BAD[0]); b++) {
    wire good, w;
    wire_make(&t, &s, 20, &good);
    wire_make(&t, &s, 20, &w);
    BAD[b].spoil(&w);
    ys__asm *a;
    assert_int_equal(ys__asm_create(YS__RX_WANT_TABLE, NULL, &a), YS_OK);
    heard h = {0};
    ys__asm_header(a, &w.header, 1, DDS_ALIVE_INSTANCE_STATE);
    for (uint32_t k = 0; k < w.plan.n_chunks; k++)
      ys__asm_chunk(a, &w.chunks[k]);
    drain(a, &h);
    if (h.ready != 0)
      fail_msg("%s: a table was handed on", BAD[b].name);
    if (h.errors == 0 || strstr(h.last_error, BAD[b].message) == NULL)
      fail_msg("%s: expected an error with '%s', got %d errors, last '%s'", BAD[b].name,
               BAD[b].message, h.errors, h.last_error);
    /* The good samples (a second server of the file) complete it. */
    ys__asm_header(a, &good.header, 1, DDS_ALIVE_INSTANCE_STATE);
    for (uint32_t k = 0; k < good.plan.n_chunks; k++)
      ys__asm_chunk(a, &good.chunks[k]);
    drain(a, &h);
    if (h.ready != 1)
      fail_msg("%s: the good samples did not complete the table (%s)", BAD[b].name, h.last_error);
    assert_same_table(&t, h.table.table);
    ys__rx_event_release(&h.table);
    ys__asm_destroy(a);
    wire_free(&w);
    wire_free(&good);
  }
  wire_free(&other_wire);
  ys_table_free(&other_table);
  ys_summary_free(&s);
  ys_table_free(&t);
}

/* A chunk never sent: no table, and the pending list says which. The header
 * withdrawn: the table is dropped with a message. */
static void missing_chunk(void **state)
{
  (void)state;
  ys_table t;
  make_table(2, 2, 1, 5, 5, &t); /* 100 points + 4 references */
  wire w;
  wire_make(&t, NULL, 10, &w);
  ys__asm *a;
  assert_int_equal(ys__asm_create(YS__RX_WANT_LUT, NULL, &a), YS_OK);
  heard h = {0};
  ys__asm_header(a, &w.header, 1, DDS_ALIVE_INSTANCE_STATE);
  for (uint32_t k = 0; k < w.plan.n_chunks; k++)
    if (k != 6)
      ys__asm_chunk(a, &w.chunks[k]);
  drain(a, &h);
  assert_int_equal(h.ready, 0);
  assert_int_equal(h.errors, 0);
  assert_int_equal(h.headers, 1);
  char pending[1024];
  assert_int_equal(ys__asm_pending(a, pending, sizeof(pending)), 1);
  assert_non_null(strstr(pending, "table chunky (content "));
  assert_non_null(strstr(pending, "header received, 10 of 11 chunks, first missing 6"));
  ys__asm_header(a, &w.header, 0, DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE);
  drain(a, &h);
  assert_int_equal(h.withdrawn, 1);
  assert_non_null(strstr(h.last_error, "withdrawn with 10 of 11 chunks received"));
  assert_int_equal(h.ready, 0);
  ys__asm_destroy(a);
  wire_free(&w);
  ys_table_free(&t);
}

/* Only the job asked for is assembled. */
static void job_filter(void **state)
{
  (void)state;
  ys_table t;
  make_table(1, 1, 3, 3, 2, &t);
  wire w;
  wire_make(&t, NULL, 0, &w);
  ys__asm *a;
  assert_int_equal(ys__asm_create(YS__RX_WANT_TABLE, "another", &a), YS_OK);
  heard h = {0};
  ys__asm_header(a, &w.header, 1, DDS_ALIVE_INSTANCE_STATE);
  ys__asm_chunk(a, &w.chunks[0]);
  drain(a, &h);
  assert_int_equal(h.ready + h.headers + h.errors, 0);
  ys__asm_destroy(a);
  wire_free(&w);
  ys_table_free(&t);
}

/* The publisher's limits: chunk size, and summaries shaped unlike the table. */
static void plan_limits(void **state)
{
  (void)state;
  ys_table t;
  ys_summary s;
  make_table(2, 2, 2, 3, 1, &t);
  make_summary(&t, 1, &s);
  ys__table_plan p;
  ys_diag d;
  ys_diag_clear(&d);
  assert_int_equal(ys__table_plan_make(&t, NULL, YS__CHUNK_RECORDS_MAX + 1, &p, &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "chunk_records");
  const double yaw1 = s.yaw[1];
  s.yaw[1] += 1e-9;
  ys_diag_clear(&d);
  assert_int_equal(ys__table_plan_make(&t, &s, 0, &p, &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "yaw");
  s.yaw[1] = yaw1;
  s.wind_speed[1] = 9.0; /* the table's is 9.5 */
  ys_diag_clear(&d);
  assert_int_equal(ys__table_plan_make(&t, &s, 0, &p, &d), YS_ERR_RANGE);
  assert_string_equal(d.field, "wind_speed");
  ys_summary_free(&s);
  ys_table_free(&t);
}

/* A Job sample with the wind-speed axis: rebuilt by a worker to the same
 * job (the same hash, the model's wind speed the axis' first), and every
 * kind of bad wind-speed axis refused naming the axis. */
static void job_sample_wind_speed(void **state)
{
  (void)state;
  ys_job job, back;
  make_job(2, 2, 3, 3, 2, &job);
  assert_int_equal(job.wind_speed.n, 3);
  ys__cut cut, cut2;
  ys_diag d;
  ys_diag_clear(&d);
  assert_int_equal(ys__cut_make(&job, 1, 0, &cut, &d), YS_OK);
  assert_int_equal(cut.n_pairs, 12);
  /* a curved blade travels with its offsets */
  for (size_t i = 0; i < job.turbine.n_nodes; i++) {
    job.turbine.node_prebend[i] = -0.02 * job.turbine.node_r[i];
    job.turbine.node_sweep[i] = 0.3;
  }
  yawsweep_Job s;
  assert_int_equal(ys__job_to_sample(&job, "c", &cut, &s), YS_OK);
  assert_int_equal(s.protocol, yawsweep_PROTOCOL_VERSION);
  assert_int_equal(yawsweep_PROTOCOL_VERSION, 11);
  assert_int_equal(s.wind_speed._length, 3);
  assert_int_equal(ys__job_from_sample(&s, &back, &cut2, &d), YS_OK);
  assert_true(ys_job_hash(&back) == ys_job_hash(&job));
  assert_true(back.model.u_hub == 8.0 && back.wind_speed.v[2] == 11.0);
  assert_memory_equal(&cut, &cut2, sizeof(cut));
  /* The turbine's sources travel with the job, checked on arrival. */
  assert_int_equal(back.turbine.n_sources, 2);
  assert_memory_equal(back.turbine.sources, job.turbine.sources, 2 * sizeof(ys_source));
  assert_int_equal(ys_turbine_curved(&back.turbine), 1);
  assert_memory_equal(back.turbine.node_prebend, job.turbine.node_prebend,
                      job.turbine.n_nodes * sizeof(double));
  assert_memory_equal(back.turbine.node_sweep, job.turbine.node_sweep,
                      job.turbine.n_nodes * sizeof(double));
  ys_job_free(&back);
  s.turbine.sources._buffer[1].sha256[63] = 'g';
  ys_diag_clear(&d);
  assert_int_equal(ys__job_from_sample(&s, &back, NULL, &d), YS_ERR_INVAL);
  printf("    -> %s: %s\n", d.field, d.msg);
  assert_string_equal(d.field, "turbine.sources[1].sha256");
  s.turbine.sources._buffer[1].sha256[63] = job.turbine.sources[1].sha256[63];
  /* Bad axes: outside (0, 100], not finite, empty, not increasing, and a
   * value the coordinator's hash does not cover. */
  double bad[3];
  s.wind_speed._buffer = bad;
  const struct {
    double v[3];
    uint32_t n;
    int rc;
    const char *msg;
  } cases[] = {
      {{8.0, 9.5, 150.0},
       3,
       YS_ERR_RANGE,
       "value 3 of axis 'wind_speed' (150 m s-1) is outside (0, 100]"},
      {{0.0, 9.5, 11.0}, 3, YS_ERR_RANGE, "outside (0, 100]"},
      {{8.0, NAN, 11.0}, 3, YS_ERR_NONFINITE, "value 2 of axis 'wind_speed' is not finite"},
      {{8.0, 8.0, 11.0}, 3, YS_ERR_RANGE, "not strictly increasing at value 2"},
      {{8.0, 9.5, 11.0}, 0, YS_ERR_RANGE, "axis 'wind_speed' has 0 values"},
      {{8.0, 9.5, 11.5}, 3, YS_ERR_MISMATCH, "the job received hashes to"},
  };
  for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
    memcpy(bad, cases[k].v, sizeof(bad));
    s.wind_speed._length = s.wind_speed._maximum = cases[k].n;
    ys_diag_clear(&d);
    const int rc = ys__job_from_sample(&s, &back, NULL, &d);
    printf("    -> %s: %s\n", d.field, d.msg);
    assert_int_equal(rc, cases[k].rc);
    assert_non_null(strstr(d.msg, cases[k].msg));
    assert_string_equal(d.field, cases[k].rc == YS_ERR_MISMATCH ? "job_hash" : "wind_speed");
  }
  ys__job_sample_release(&s);
  ys_job_free(&job);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(job_sample_wind_speed),
    cmocka_unit_test(roundtrip_any_order),
    cmocka_unit_test(bad_samples_refused),
    cmocka_unit_test(missing_chunk),
    cmocka_unit_test(job_filter),
    cmocka_unit_test(plan_limits),
};

YS_TEST_MAIN(tests)
