/* ys__kcache.h: the host-shared store of the sector BEM's root-table chunks
 * (kcache.c; docs/performance.md, "Root tables shared by a host's
 * workers"). One file per rotor slot (a pitch and a set of momentum
 * options: every station's table, or every station's skew family), named
 * by the SHA-256 of everything a chunk's bits depend on. A chunk is read
 * from the file when another process (or an earlier run) wrote it, else
 * built and written; a chunk read is checked, never trusted. */
#ifndef YS__KCACHE_H
#define YS__KCACHE_H

#include <stddef.h>
#include <stdint.h>

#include "ys__kernel.h"

typedef struct ys__kcache ys__kcache;

/* The digest of a rotor's polar tables, for the keys of all its slots:
 * state 0 not computed yet (ys__kcache_open does, once), 1 d holds it, -1
 * it could not be computed. Owned by the rotor, used under its lock. */
typedef struct ys__kpolar_key {
  int state;
  unsigned char d[32];
} ys__kpolar_key;

/* The open file of one slot: the n_station stations' constants at its
 * pitch, the options (cfg->s2 unused), `family` when each station has
 * YS__KSKEW_N + 1 tables (a skewed closure), `polars` the rotor's digest
 * of their polars. NULL when the cache is off
 * or cannot be used (counted in ys_table_cache_stats.refused): the
 * tables are then built in the process as without it. */
ys__kcache *ys__kcache_open(const ys__kstation *st, size_t n_station, const ys__kcfg *cfg,
                            int family, ys__kpolar_key *polars);
void ys__kcache_close(ys__kcache *c);

/* Station j's arrays in the file's mapping, which its tables use as their
 * own: phi, dphi (dphis, dsu: a family's, else NULL) and ok, each of
 * (YS__KSKEW_N + 1) (2 YS__KTABLE_N + 1) nodes for a family (skew node s
 * at s (2 YS__KTABLE_N + 1)), else 2 YS__KTABLE_N + 1. dphis, dsu may be
 * NULL pointers when not wanted. */
void ys__kcache_arrays(const ys__kcache *c, size_t station, double **phi, double **dphi,
                       double **dphis, double **dsu, uint8_t **ok);
/* Whether chunk `chunk` (nodes c0 .. c0 + cnt - 1) of table `table`
 * (station j's, or station j's skew node s: j (YS__KSKEW_N + 1) + s) is in
 * the arrays, written by a process (this one or another) and checked:
 * @retval 1 yes (read from the host's cache), 0 not there, -1 there but
 * failing its check */
int ys__kcache_check(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt);
/* Makes the chunk's pages writable before it is built: allocated in the
 * file (within the budget); when the file or the budget cannot take them,
 * the slot's blocks become this process's own (once, for the rest of the
 * slot's life: the chunks it has are kept, nothing more is read from or
 * written to the file). @retval 1 shared (then ys__kcache_built, which
 * marks the chunk), 0 private (built for this process only), -1 out of
 * memory (do not build) */
int ys__kcache_prepare(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt);
/* ys__kcache_prepare for the chunks c_first .. c_last at once (one
 * allocation per array), where the budget and the file system take them;
 * what it leaves, ys__kcache_prepare does page by page. */
void ys__kcache_prepare_range(ys__kcache *c, size_t table, int32_t c_first, int32_t c_last);
/* After building a chunk that ys__kcache_prepare made `shared` (its value):
 * when 1, marks it (its checksum, with release order). */
void ys__kcache_built(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt,
                      int shared);
/* Claims the chunk for building it: its mark from 0 to this process's
 * claim (pid and time, by compare-and-swap: no system call), so that
 * another process of the host needing it builds something else meanwhile;
 * a claim whose process is gone, or older than 2 s, is taken over.
 * `wait`: waits for another process's claim to go (up to about 4 s, then
 * builds without one). @retval 1 claimed (ys__kcache_release with
 * *token), 2 the chunk was written meanwhile (or its mark is damaged):
 * check it again, 0 another process holds it (only without wait), -1 no
 * claim (build anyway) */
int ys__kcache_claim(ys__kcache *c, size_t table, int32_t chunk, int wait, uint64_t *token);
/* Gives the claim back unless the chunk's mark replaced it. */
void ys__kcache_release(ys__kcache *c, size_t table, int32_t chunk, uint64_t token);
/* Counts a chunk that failed its check (ys_table_cache_stats.rejected). */
void ys__kcache_count_rejected(void);
/* Counts a chunk built in this process (ys_table_cache_stats.built). */
void ys__kcache_count_built(void);

#endif
