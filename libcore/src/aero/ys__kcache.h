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

/* The open file of one slot: the n_station stations' constants at its
 * pitch, the options (cfg->s2 unused), `family` when each station has
 * YS__KSKEW_N + 1 tables (a skewed closure). NULL when the cache is off
 * or cannot be used (the reason counted and, once, logged): the tables
 * are then built in the process as without it. */
ys__kcache *ys__kcache_open(const ys__kstation *st, size_t n_station, const ys__kcfg *cfg,
                            int family);
void ys__kcache_close(ys__kcache *c);

/* The nodes c0 .. c0 + cnt - 1 of chunk `chunk` of table `table` (station
 * j, or station j's skew node s: j (YS__KSKEW_N + 1) + s) into the arrays
 * (dphis, dsu NULL outside a family). @retval 1 read and checked, 0 not
 * there, -1 there but failing its check (counted; then, as for 0, nothing
 * is written to the arrays) */
int ys__kcache_get(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt, double *phi,
                   double *dphi, double *dphis, double *dsu, uint8_t *ok);
/* Claims the record for building it: a lock on its bytes (an open file
 * description lock, which the kernel drops when the process dies), so that
 * another process of the host needing it builds something else meanwhile.
 * `wait`: waits up to about 2 s for another process's claim to go (then
 * builds without one). @retval 1 claimed (ys__kcache_release), 0 another
 * process holds it (only without wait), -1 no claim (build anyway) */
int ys__kcache_claim(ys__kcache *c, size_t table, int32_t chunk, int wait);
void ys__kcache_release(ys__kcache *c, size_t table, int32_t chunk);
/* Writes a chunk just built (best effort: skipped when the budget or the
 * file system is full, or another process wrote it first). */
void ys__kcache_put(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt,
                    const double *phi, const double *dphi, const double *dphis, const double *dsu,
                    const uint8_t *ok);

/* Counts a chunk built in this process (ys_table_cache_stats.built). */
void ys__kcache_count_built(void);

#endif
