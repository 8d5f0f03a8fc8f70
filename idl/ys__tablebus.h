/* ys__tablebus.h: finished tables on the bus (protocol 6). A table travels
 * as one yawsweep/Table sample, the header (what the table is, its axes,
 * its summaries), and yawsweep/TableChunk samples that carry its values: a
 * stream of records, the cells in table order followed by the aligned
 * references, cut into chunks of chunk_records records. No sample is larger
 * than a chunk (about 7.9 MB by default) whatever the size of the table, a
 * writer keeps one sample per chunk for late joiners (KEEP_LAST 1 per
 * instance, TRANSIENT_LOCAL), and a receiver places each chunk straight
 * into the final array (a ys_table, or a ys_lut for a controller) as it
 * comes, in any order.
 *
 * Integrity (docs/dds.md has the byte order): the content hash is FNV-1a
 * (64 bit) over the job hash, the axes, every cell and reference record and,
 * when the table has them, the summaries. Each chunk carries the hash state
 * before and after its records (hash_in, hash_out), so a receiver checks a
 * chunk on its own when it arrives, before it touches the table; once it has
 * every chunk it checks the chain (the first hash_in is the hash of the
 * header's axes, each hash_in the previous chunk's hash_out, the last
 * hash_out the header's values_hash), and the header's values_hash and
 * summaries give its content hash. A table is handed on only when all of
 * that holds: never a wrong or a partial one.
 *
 * Part of the yawsweep_bus library (tablebus.c). The receiver runs a thread
 * of its own; nothing here prints: problems come back as events or
 * ys_diag. */
#ifndef YS__TABLEBUS_H
#define YS__TABLEBUS_H

#include <stddef.h>
#include <stdint.h>

#include "yawsweep/lut.h"
#include "yawsweep/summary.h"
#include "yawsweep/table.h"
#include "ys__bus.h"
#include "ys__cell.h"

/* Records per chunk: the default of yawsweep's writers (a cell record is 72
 * bytes of CDR: about 7.9 MB per chunk) and the largest a receiver accepts. */
#define YS__CHUNK_RECORDS_DEFAULT yawsweep_TABLE_CHUNK_RECORDS
#define YS__CHUNK_RECORDS_MAX     (1u << 20)
/* The summaries travel in the header: at most this many values (doubles
 * and statuses together, about 32 MB), far more than `summarize` makes in
 * a day. */
#define YS__SUMMARY_MAX_VALUES (1u << 22)

/* ---- a table cut into chunks, and its hashes ---- */

typedef struct ys__table_plan {
  uint64_t points, pairs;
  uint32_t chunk_records, n_chunks;
  uint64_t prefix_hash;         /* after the job hash, the axes and gain_relative */
  uint64_t *hash_out;           /* per chunk: the state after its last record */
  uint64_t values_hash;         /* after the last record: hash_out[n_chunks - 1] */
  uint64_t content_hash;        /* values_hash continued over the summaries, if any */
  yawsweep_SourceFile *sources; /* the table's source files as the header carries them */
  uint32_t n_sources;
} ys__table_plan;

/* Cuts table `t` (with summaries `s`, NULL if none) into chunks of
 * `chunk_records` records (0: YS__CHUNK_RECORDS_DEFAULT) and computes every
 * hash (one pass over the table).
 * @retval YS_OK
 * @retval YS_ERR_RANGE  chunk_records above YS__CHUNK_RECORDS_MAX, too many
 *                       chunks, or summaries above YS__SUMMARY_MAX_VALUES
 *                       or shaped unlike the table (d names the field)
 * @retval YS_ERR_INVAL, YS_ERR_NOMEM */
int ys__table_plan_make(const ys_table *t, const ys_summary *s, uint32_t chunk_records,
                        ys__table_plan *p /* out */, ys_diag *d);
void ys__table_plan_free(ys__table_plan *p);

/* The content hash of a table with summaries `s` (NULL: none), as the
 * Table key carries it. 0 when the table cannot be hashed (empty). */
uint64_t ys__table_content_hash(const ys_table *t, const ys_summary *s);

/* The header sample of a planned table. Its sequences point into t and s
 * (no copy, nothing to free); t and s must outlive the write. */
void ys__table_header_fill(const ys_table *t, const ys_summary *s, const ys__table_plan *p,
                           yawsweep_Table *h /* out */);

/* Scratch for building chunk samples: one array of up to `records` records
 * per TableChunk sequence (YS_CELL_MAP: a value's cells, and its
 * references' as ref_<name> where the reference has it). */
typedef struct ys__chunk_buf {
  uint32_t records;
#define YS__CHUNK_BUF_MEMBER(name, kind, ref, csv, check, units, ln, aln)                          \
  YS_CELL_CTYPE_##kind *name;                                                                      \
  YS__CELL_IF_##ref(YS_CELL_CTYPE_##kind *ref_##name;)
  YS_CELL_MAP(YS__CHUNK_BUF_MEMBER)
#undef YS__CHUNK_BUF_MEMBER
} ys__chunk_buf;

/* @retval YS_OK, YS_ERR_NOMEM */
int ys__chunk_buf_init(ys__chunk_buf *b, uint32_t records);
void ys__chunk_buf_free(ys__chunk_buf *b);

/* Chunk k of a planned table; its sequences point into b (records at least
 * p->chunk_records). */
void ys__table_chunk_fill(const ys_table *t, const ys__table_plan *p, uint32_t k, ys__chunk_buf *b,
                          yawsweep_TableChunk *c /* out */);

/* ---- publishing ---- */

typedef struct ys__table_pub {
  dds_entity_t header, chunk; /* the Table and TableChunk writers */
  ys__chunk_buf buf;
} ys__table_pub;

/* Creates the two writers (the topics' QoS, ys__writer).
 * @retval YS_OK, YS_ERR_DDS (d says which writer and Cyclone's message; with
 *         DDS Security: not permitted) */
int ys__table_pub_open(ys__bus *b, ys__table_pub *p, ys_diag *d);

/* Publishes a table (and its summaries, NULL if none): the header, then every
 * chunk. A write that Cyclone holds back because a reader is slow to
 * acknowledge (max_blocking_time) is tried again, a few times. The writers
 * keep one sample per chunk (TRANSIENT_LOCAL, KEEP_LAST 1 per instance): a
 * table on the bus costs its server about 74 bytes a point in Cyclone's
 * writer history, and nothing else once the caller frees the table.
 * *content_hash (NULL if not needed) gets the key.
 * @retval YS_OK, YS_ERR_RANGE (as ys__table_plan_make), YS_ERR_NOMEM,
 *         YS_ERR_DDS (a write failed; d says which chunk and why) */
int ys__table_publish(ys__table_pub *p, const ys_table *t, const ys_summary *s,
                      uint32_t chunk_records, uint64_t *content_hash, ys_diag *d);

/* Frees the scratch; the writers go with the participant. */
void ys__table_pub_close(ys__table_pub *p);

/* ---- receiving ---- */

typedef enum ys__rx_kind {
  YS__RX_HEADER = 1, /* a valid header of a table (new, or again alive) */
  YS__RX_READY,      /* a table complete and checked: table/summary/lut below */
  YS__RX_ERROR,      /* a sample refused, or a table that does not check: msg */
  YS__RX_GONE,       /* the header's writers are gone (server stopped) */
  YS__RX_WITHDRAWN   /* the header instance was disposed */
} ys__rx_kind;

/* What a receiver builds. */
enum { YS__RX_WANT_TABLE = 1, YS__RX_WANT_LUT = 2 };

typedef struct ys__rx_event {
  ys__rx_kind kind;
  char job_id[128]; /* as the sample gave it (sanitize before printing) */
  uint64_t content_hash, job_hash, points;
  uint32_t n_chunks;
  char created[32], software_version[32];
  /* READY, owned by the event until ys__rx_event_release() (set a pointer
   * to NULL to keep what it pointed to): */
  ys_table *table;     /* YS__RX_WANT_TABLE */
  ys_summary *summary; /* YS__RX_WANT_TABLE, NULL when the table has none */
  ys_lut *lut;         /* YS__RX_WANT_LUT, with the summaries (ys_lut_get_summary) */
  char msg[1400];      /* ERROR: "table JOB (content HASH): chunk K: FIELD: why" */
} ys__rx_event;

void ys__rx_event_release(ys__rx_event *ev);

/* The assembler, without DDS: fed samples, gives events (ys__asm_next).
 * Unit tests use it directly; ys__table_rx wraps it with readers and a
 * thread. Keeps at most YS__ASM_MAX_TABLES tables (in progress or done). */
#define YS__ASM_MAX_TABLES 256
typedef struct ys__asm ys__asm;
/* want: YS__RX_WANT_* bits; job: only this job id (NULL: any).
 * @retval YS_OK, YS_ERR_INVAL, YS_ERR_NOMEM */
int ys__asm_create(int want, const char *job, ys__asm **out);
void ys__asm_destroy(ys__asm *a);
/* A Table sample: valid data, or (valid == 0) an instance state change with
 * the key fields only (instance_state a DDS_*_INSTANCE_STATE). */
void ys__asm_header(ys__asm *a, const yawsweep_Table *h, int valid, int instance_state);
/* A valid TableChunk sample. */
void ys__asm_chunk(ys__asm *a, const yawsweep_TableChunk *c);
/* The next event. @retval 1 *ev filled (release it), 0 none */
int ys__asm_next(ys__asm *a, ys__rx_event *ev);
/* One line per table still incomplete ("table JOB (content HASH): header
 * received, 17 of 50 chunks, first missing 3"), into buf. Returns the
 * number of such tables. */
size_t ys__asm_pending(const ys__asm *a, char *buf, size_t n);

/* The receiver on a bus: a Table and a TableChunk reader (RELIABLE,
 * TRANSIENT_LOCAL, KEEP_LAST 1; chunks at most YS__CHUNK_READER_MAX_SAMPLES
 * untaken) and a thread that takes their samples as they come and feeds the
 * assembler, so that chunks never pile up in the reader's cache while the
 * caller is busy.
 * @retval YS_OK, YS_ERR_DDS (d says which reader), YS_ERR_NOMEM */
typedef struct ys__table_rx ys__table_rx;
int ys__table_rx_start(ys__bus *b, int want, const char *job, ys__table_rx **out, ys_diag *d);
/* Waits up to `timeout` s for the next event.
 * @retval 1 *ev filled (release it), 0 none within the time */
int ys__table_rx_next(ys__table_rx *rx, double timeout, ys__rx_event *ev);
/* As ys__asm_pending. */
size_t ys__table_rx_pending(ys__table_rx *rx, char *buf, size_t n);
/* Stops the thread and frees everything not handed on (NULL allowed). */
void ys__table_rx_stop(ys__table_rx *rx);

#endif
