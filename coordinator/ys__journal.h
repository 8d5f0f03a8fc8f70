/* ys__journal.h: the coordinator's crash journal, a small SQLite database
 * (WAL mode) that holds every accepted result before it counts as done, so
 * that a coordinator restarted on the same job resumes instead of starting
 * over. Independent of libcore: it stores opaque records under 32-bit keys
 * (the coordinator uses the flat (shear, veer) pair index) and a list of
 * identity fields that must match for the journal to be reused.
 *
 * One process holds a journal at a time (SQLite's exclusive locking mode: the
 * lock is taken when the journal is opened and released when the process
 * closes it or dies). Not thread-safe: one thread uses a handle. */
#ifndef YS__JOURNAL_H
#define YS__JOURNAL_H

#include <stddef.h>
#include <stdint.h>

/* Results: 0 success, negative failure (the message buffer says why). */
enum {
  YS__JOURNAL_OK = 0,
  YS__JOURNAL_ERR_IO = -1,       /* cannot create, open, read or write the file */
  YS__JOURNAL_ERR_MISMATCH = -2, /* written for another job (identity fields differ) */
  YS__JOURNAL_ERR_BUSY = -3,     /* another process holds it */
  YS__JOURNAL_ERR_CORRUPT = -4,  /* not a yawsweep journal, or a malformed record */
  YS__JOURNAL_ERR_NOMEM = -5,
  YS__JOURNAL_ERR_INVAL = -6 /* bad argument */
};

/* How hard a commit pushes to the disk (PRAGMA synchronous in WAL mode).
 * NORMAL: a commit survives the death of the process (the write is in the
 * WAL file when ys__journal_put returns); after an operating-system crash or
 * power loss the last commits may be missing but the database is consistent.
 * FULL: fsync at every commit, so a commit survives power loss too. */
typedef enum ys__journal_sync {
  YS__JOURNAL_SYNC_NORMAL = 0,
  YS__JOURNAL_SYNC_FULL = 1
} ys__journal_sync;

/* One identity field: what the journal was written for. Every field whose
 * `informational` is 0 must be equal, byte for byte, for an existing journal
 * to be reused; informational fields are stored and shown but not compared. */
typedef struct ys__journal_field {
  const char *key;   /* e.g. "job_hash", "grid.yaw" */
  const char *value; /* a printable description, compared as a string */
  int informational;
} ys__journal_field;

/* One record: `size` bytes under `key`; `seconds` and `source` (NULL = "")
 * are provenance (compute time, worker id), returned by scans. */
typedef struct ys__journal_rec {
  uint32_t key;
  const void *data;
  size_t size;
  double seconds;
  const char *source;
} ys__journal_rec;

typedef struct ys__journal ys__journal;

/* Opens the journal at `path`, creating it (with the fields) when it does not
 * exist or is empty; an existing journal must carry equal identity fields.
 * *created is set to 1 when the file was made now (NULL if not needed). On a
 * mismatch, msg lists every field that differs with both values.
 * @retval YS__JOURNAL_OK, YS__JOURNAL_ERR_IO, YS__JOURNAL_ERR_MISMATCH,
 *         YS__JOURNAL_ERR_BUSY, YS__JOURNAL_ERR_CORRUPT, YS__JOURNAL_ERR_NOMEM,
 *         YS__JOURNAL_ERR_INVAL */
int ys__journal_open(const char *path, size_t n_fields, const ys__journal_field *fields,
                     ys__journal_sync sync, ys__journal **out,
                     int *created /* NULL if not needed */, char *msg, size_t n_msg);

/* Calls fn for every record in key order; fn returns 0 to go on, non-zero to
 * stop (ys__journal_scan then returns that value). The data pointer is valid
 * during the call only.
 * @retval YS__JOURNAL_OK, YS__JOURNAL_ERR_IO, fn's non-zero value */
int ys__journal_scan(ys__journal *j, int (*fn)(void *arg, const ys__journal_rec *rec), void *arg,
                     char *msg, size_t n_msg);

/* Stores n records in one transaction (a record with an existing key
 * replaces it); returns once the transaction is committed at the journal's
 * sync level. @retval YS__JOURNAL_OK, YS__JOURNAL_ERR_IO, YS__JOURNAL_ERR_INVAL */
int ys__journal_put(ys__journal *j, size_t n, const ys__journal_rec *recs, char *msg, size_t n_msg);

/* Number of records, or a negative YS__JOURNAL_ERR_*. */
long long ys__journal_count(ys__journal *j);

/* Closes the handle (checkpointing the WAL into the database); NULL allowed. */
void ys__journal_close(ys__journal *j);

/* Deletes a closed journal and its -wal and -shm companions.
 * @retval YS__JOURNAL_OK, YS__JOURNAL_ERR_IO (errno says why) */
int ys__journal_remove(const char *path);

#endif
